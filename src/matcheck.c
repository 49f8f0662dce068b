/* A MATLAB v5/v7 file's layout checked before libmatio reads it (issue 11:
 * untrusted input).  libmatio allocates what a variable's header claims
 * (its name, its dimensions, a compressed variable's inflated size) before
 * it can know that the file holds it: a fuzzed 0.5 kB file asked it for
 * 3.9 GB.  Here every top-level element is walked with its 8-byte tag:
 *
 *   file:     128-byte header (text, subsystem offset, version, endian "IM"/"MI"),
 *             then elements  [type u32][bytes u32][data, padded to 8]
 *   element:  miMATRIX (14): [flags: miUINT32 x2][dims: miINT32 x rank][name: miINT8]...
 *             miCOMPRESSED (15): zlib stream of one miMATRIX element
 *   small:    a tag whose upper 16 bits are non-zero holds bytes << 16 | type
 *             and up to 4 bytes of data in its second word
 *
 * and refused (naming the variable's index and byte offset) when an element
 * runs past the end of the file, a compressed one does not inflate to a
 * miMATRIX, its dimensions hold more samples than 1000x the file could
 * carry, its rank is over 32 or its name over 63 characters (MATLAB's
 * limit), its data's tag claims more bytes than its element holds, or it is
 * not a plain real numeric or char array (complex, cell, struct, object and
 * sparse variables are refused: save each channel as a variable of its own).  MATLAB 7.3 files (version word 0x0200) are HDF5 and go to
 * libmatio unchecked; level 4 files are refused. */
#include "matcheck.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#define MAT_INT8 1
#define MAT_INT32 5
#define MAT_UINT32 6
#define MAT_MATRIX 14
#define MAT_COMPRESSED 15
#define HEAD_BYTES 4096 /* of a variable's element: flags, dims and name fit in it */

static uint32_t rd32(const unsigned char *p, int swap) {
  uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
  if (swap) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  return v;
}

/* the next sub-element of a miMATRIX at *pos in p[0..avail): its type, size
 * and data; 0 when it does not fit in what was read */
static int sub_element(const unsigned char *p, size_t avail, size_t *pos, int swap, uint32_t *type, uint32_t *nb,
                       const unsigned char **data) {
  if (*pos + 8 > avail) return 0;
  uint32_t w = rd32(p + *pos, swap);
  if (w >> 16) { /* small element */
    *type = w & 0xffff, *nb = w >> 16;
    if (*nb > 4) return 0;
    *data = p + *pos + 4;
    *pos += 8;
    return 1;
  }
  *type = w, *nb = rd32(p + *pos + 4, swap);
  if ((uint64_t)*pos + 8 + *nb > avail) return 0;
  *data = p + *pos + 8;
  *pos += 8 + (((size_t)*nb + 7) & ~(size_t)7);
  return 1;
}

static size_t class_bytes(unsigned c) {
  switch (c) {
  case 4: return 2;  /* char (UTF-16) */
  case 6: return 8;  /* double */
  case 7: return 4;  /* single */
  case 8: case 9: return 1;
  case 10: case 11: return 2;
  case 12: case 13: return 4;
  case 14: case 15: return 8;
  default: return 0;
  }
}

static const char *class_name(unsigned c) {
  switch (c) {
  case 1: return "cell array";
  case 2: return "struct";
  case 3: return "object";
  case 5: return "sparse matrix";
  default: return "variable of an unknown class";
  }
}

/* one miMATRIX's header: p holds its first `avail` bytes (of `total`) */
static wr_status check_matrix(const char *path, int idx, long off, const unsigned char *p, size_t avail,
                              uint64_t total, int swap, long fbytes, wr_error *err) {
  size_t pos = 0;
  uint32_t type, nb;
  const unsigned char *d;
  double cap = 1000.0 * (double)fbytes + 1e6; /* bytes a channel may claim (zlib: < 1000:1) */
  if (!sub_element(p, avail, &pos, swap, &type, &nb, &d) || type != MAT_UINT32 || nb != 8)
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): malformed array flags", path, idx, off);
  uint32_t flags = rd32(d, swap);
  unsigned cls = flags & 0xff;
  if (flags & 0x800) /* complex: a second data part; not a channel */
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: variable %d (byte %ld) is complex: winkrock reads real numeric vectors (and char units)",
                        path, idx, off);
  size_t esz = class_bytes(cls);
  if (!esz)
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: variable %d (byte %ld) is a %s: winkrock reads numeric vectors (and char units); save "
                        "each channel as a variable of its own", path, idx, off, class_name(cls));
  if (!sub_element(p, avail, &pos, swap, &type, &nb, &d) || type != MAT_INT32 || nb % 4 || nb < 8 || nb > 128)
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): malformed dimensions", path, idx, off);
  double count = 1;
  for (uint32_t k = 0; k < nb / 4; ++k) count *= (double)rd32(d + 4 * k, swap);
  if (count * (double)esz > cap)
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: variable %d (byte %ld) claims %.4g values, more than the %ld-byte file can hold", path,
                        idx, off, count, fbytes);
  if (!sub_element(p, avail, &pos, swap, &type, &nb, &d) || type != MAT_INT8 || nb > 63)
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): malformed name (or over 63 characters)",
                        path, idx, off);
  if (pos > total)
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): its header runs past its element", path,
                        idx, off);
  /* the data's own tag: libmatio allocates the bytes it claims (a fuzzed
   * 64-byte char variable claimed 1.9 GB) */
  if (pos == total) return WR_OK; /* no data */
  if (pos + 8 > avail)
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): truncated data tag", path, idx, off);
  uint32_t w = rd32(p + pos, swap);
  uint64_t dn = w >> 16 ? (w >> 16) : rd32(p + pos + 4, swap);
  if ((w >> 16 && dn > 4) || pos + 8 + (w >> 16 ? 0 : dn) > total) /* a small element holds its <= 4 bytes */
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: variable %d (byte %ld): its data claim %llu bytes, past the end of its %llu-byte element",
                        path, idx, off, (unsigned long long)dn, (unsigned long long)total);
  return WR_OK;
}

/* a compressed element's first bytes, inflated into out[0..*got) */
static int inflate_head(const unsigned char *in, size_t n_in, unsigned char *out, size_t n_out, size_t *got) {
  z_stream z;
  memset(&z, 0, sizeof z);
  if (inflateInit(&z) != Z_OK) return -1;
  z.next_in = (unsigned char *)in, z.avail_in = (uInt)n_in;
  z.next_out = out, z.avail_out = (uInt)n_out;
  int r = inflate(&z, Z_SYNC_FLUSH);
  *got = n_out - z.avail_out;
  inflateEnd(&z);
  return r == Z_OK || r == Z_STREAM_END || r == Z_BUF_ERROR ? 0 : -1;
}

wr_status wr_mat_precheck(const char *path, wr_error *err) {
  FILE *f = fopen(path, "rb");
  if (!f) return wr_error_set(err, WR_ERR_IO, "", NAN, "cannot open MATLAB file '%s'", path);
  fseek(f, 0, SEEK_END);
  long fbytes = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char hdr[128];
  wr_status st = WR_OK;
  if (fbytes < 128 || fread(hdr, 1, 128, f) != 128) {
    fclose(f);
    return wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: not a MATLAB v5/v7 file (shorter than its 128-byte header)",
                        path);
  }
  int swap;
  if (hdr[126] == 'I' && hdr[127] == 'M') swap = 0;
  else if (hdr[126] == 'M' && hdr[127] == 'I') swap = 1;
  else {
    fclose(f);
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: not a MATLAB v5/v7 file (no endian mark at byte 126); level 4 files are not read", path);
  }
  /* the version word decides, as in libmatio (not the header's text: a
   * fuzzed "MATLAB 7.3" text over a v5 layout went to matio unchecked) */
  unsigned version = swap ? (unsigned)hdr[124] << 8 | hdr[125] : (unsigned)hdr[125] << 8 | hdr[124];
  if (version == 0x0200) { /* 7.3: HDF5, read by libmatio through libhdf5 */
    fclose(f);
    return WR_OK;
  }
  if (version != 0x0100) { /* libmatio would try it as a level 4 file (the fuzzer: a 1.7 GB name) */
    fclose(f);
    return wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: not a MATLAB v5/v7 file (version word 0x%04x at byte 124); level 4 files are not read",
                        path, version);
  }
  unsigned char *head = malloc(HEAD_BYTES), *comp = malloc(1 << 16);
  if (!head || !comp) {
    free(head), free(comp), fclose(f);
    return wr_error_set(err, WR_ERR_NOMEM, "", NAN, "out of memory");
  }
  long off = 128;
  for (int idx = 1; st == WR_OK && off + 8 <= fbytes; ++idx) {
    unsigned char tag[8];
    if (fseek(f, off, SEEK_SET) != 0 || fread(tag, 1, 8, f) != 8) break;
    uint32_t type = rd32(tag, swap), nb = rd32(tag + 4, swap);
    if (type >> 16) { /* a small element at the top: 8 bytes, nothing to allocate */
      off += 8;
      continue;
    }
    if ((uint64_t)off + 8 + nb > (uint64_t)fbytes) {
      st = wr_error_set(err, WR_ERR_DATA, "", NAN,
                        "%s: variable %d (byte %ld) claims %u bytes, past the end of the %ld-byte file", path, idx, off,
                        nb, fbytes);
      break;
    }
    if (type == MAT_MATRIX) {
      size_t want = nb < HEAD_BYTES ? nb : HEAD_BYTES;
      if (fread(head, 1, want, f) != want) {
        st = wr_error_set(err, WR_ERR_IO, "", NAN, "%s: read error at byte %ld", path, off);
        break;
      }
      st = check_matrix(path, idx, off, head, want, nb, swap, fbytes, err);
      off += 8 + (long)(((uint64_t)nb + 7) & ~(uint64_t)7);
    } else if (type == MAT_COMPRESSED) {
      size_t want = nb < (1u << 16) ? nb : (1u << 16), got = 0;
      if (fread(comp, 1, want, f) != want) {
        st = wr_error_set(err, WR_ERR_IO, "", NAN, "%s: read error at byte %ld", path, off);
        break;
      }
      if (inflate_head(comp, want, head, HEAD_BYTES, &got) != 0 || got < 16) {
        st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): corrupt compressed data", path, idx,
                          off);
        break;
      }
      uint32_t itype = rd32(head, swap), inb = rd32(head + 4, swap);
      if (itype != MAT_MATRIX) {
        st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): compressed data that is not an array",
                          path, idx, off);
        break;
      }
      if ((double)inb > 1000.0 * (double)fbytes + 1e6) {
        st = wr_error_set(err, WR_ERR_DATA, "", NAN,
                          "%s: variable %d (byte %ld) inflates to %u bytes, more than the %ld-byte file can hold", path,
                          idx, off, inb, fbytes);
        break;
      }
      st = check_matrix(path, idx, off, head + 8, got - 8, inb, swap, fbytes, err);
      off += 8 + (long)nb;
    } else {
      st = wr_error_set(err, WR_ERR_DATA, "", NAN, "%s: variable %d (byte %ld): an element of unknown type %u", path,
                        idx, off, type);
    }
  }
  free(head), free(comp);
  fclose(f);
  return st;
}
