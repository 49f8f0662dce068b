/* winkrock: rocking members on a Winkler foundation (umbrella header). */
#ifndef WINKROCK_H
#define WINKROCK_H
#include "winkrock/atomic.h"
#include "winkrock/case.h"
#include "winkrock/model.h"
#include "winkrock/modes.h"
#include "winkrock/rigid.h"
#include "winkrock/series.h"
#include "winkrock/status.h"
#include "winkrock/table.h"
#define WINKROCK_VERSION "0.1.0"
#endif
