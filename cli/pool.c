/* cli_parallel: n tasks on up to `jobs` threads, handed out in order (cli.h). */
#include <pthread.h>

#include "cli.h"

struct cli_pool {
  pthread_mutex_t mu;
  int next, n;
  void (*task)(void *ctx, int k, cli_pool *p);
  void *ctx;
};

void cli_pool_lock(cli_pool *p) { pthread_mutex_lock(&p->mu); }
void cli_pool_unlock(cli_pool *p) { pthread_mutex_unlock(&p->mu); }

static void *worker(void *arg) {
  cli_pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->mu);
    int k = p->next++;
    pthread_mutex_unlock(&p->mu);
    if (k >= p->n) return NULL;
    p->task(p->ctx, k, p);
  }
}

void cli_parallel(int n, int jobs, void (*task)(void *ctx, int k, cli_pool *p), void *ctx) {
  cli_pool p = {.next = 0, .n = n, .task = task, .ctx = ctx};
  pthread_mutex_init(&p.mu, NULL);
  enum { MAX_THREADS = 256 };
  pthread_t th[MAX_THREADS];
  int nt = jobs < n ? jobs : n, started = 0;
  if (nt > MAX_THREADS) nt = MAX_THREADS;
  for (int t = 0; t < nt; ++t)
    if (pthread_create(&th[started], NULL, worker, &p) == 0) ++started;
  if (started == 0) worker(&p); /* no thread could start: run them here */
  for (int t = 0; t < started; ++t) pthread_join(th[t], NULL);
  pthread_mutex_destroy(&p.mu);
}
