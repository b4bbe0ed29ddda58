/* Minimal newlib system calls for the Cortex-M7 images. Console output goes to semihosting; there is
 * no file system and no heap: _sbrk always fails, so even an accidental malloc cannot take memory
 * (and the link check rejects malloc anyway). Only what a libc function actually calls gets linked. */
#include <errno.h>
#include <stddef.h>
#include <sys/stat.h>

void nnfc_m7_semihost_write0(const char* text);
void nnfc_m7_semihost_exit(int status) __attribute__((noreturn));

#undef errno
extern int errno;

void _exit(int status) { nnfc_m7_semihost_exit(status); }

int _write(int fd, const char* buf, int len) {
  if (fd != 1 && fd != 2) {
    errno = EBADF;
    return -1;
  }
  char chunk[65];
  int done = 0;
  while (done < len) {
    int n = len - done < 64 ? len - done : 64;
    for (int i = 0; i < n; ++i) chunk[i] = buf[done + i];
    chunk[n] = '\0';
    nnfc_m7_semihost_write0(chunk);
    done += n;
  }
  return len;
}

int _read(int fd, char* buf, int len) {
  (void)fd;
  (void)buf;
  (void)len;
  errno = EBADF;
  return -1;
}
int _close(int fd) {
  (void)fd;
  errno = EBADF;
  return -1;
}
int _lseek(int fd, int off, int whence) {
  (void)fd;
  (void)off;
  (void)whence;
  errno = ESPIPE;
  return -1;
}
int _fstat(int fd, struct stat* st) {
  (void)fd;
  st->st_mode = S_IFCHR;
  return 0;
}
int _isatty(int fd) { return fd <= 2; }
int _getpid(void) { return 1; }
int _kill(int pid, int sig) {
  (void)pid;
  (void)sig;
  nnfc_m7_semihost_exit(128 + sig);
}
void* _sbrk(ptrdiff_t incr) {
  (void)incr;
  errno = ENOMEM;
  return (void*)-1;
}
