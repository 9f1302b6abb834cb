/* outfile.h - file helpers of the trajectory writers (extxyz, vtk, pdb,
 * plot): paths inside run.output_dir, folders named by a prefix, and files
 * replaced atomically. */
#ifndef JS_OUTPUT_OUTFILE_H
#define JS_OUTPUT_OUTFILE_H

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <jetspin/jetspin.h>

#define JS_PATH_MAX 4096

/* Formats a path into buf; an error (and JS_ERR_CONFIG) if it does not fit,
 * so that a long output_dir never writes to a truncated name. */
static inline int js_out_path(const js_host *host, js_ctx *ctx, char *buf,
			      size_t n, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static inline int js_out_path(const js_host *host, js_ctx *ctx, char *buf,
			      size_t n, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int w = vsnprintf(buf, n, fmt, ap);
	va_end(ap);
	if (w < 0 || (size_t)w >= n)
		return host->error(ctx, JS_ERR_CONFIG,
				   "output path too long (more than %zu "
				   "characters)",
				   n - 1);
	return JS_OK;
}

/* Creates the folders of path up to its last '/' (a prefix such as
 * "vtk/jet_" names a subfolder of the output folder). */
static inline int js_out_mkdirs(const js_host *host, js_ctx *ctx,
				const char *path)
{
	char buf[JS_PATH_MAX];
	size_t len = strlen(path);
	if (len >= sizeof buf)
		return host->error(ctx, JS_ERR_IO, "path too long: %s", path);
	memcpy(buf, path, len + 1);
	char *slash = strrchr(buf, '/');
	if (!slash || slash == buf)
		return JS_OK;
	*slash = '\0';
	for (char *p = buf + 1;; p++) {
		if (*p != '/' && *p != '\0')
			continue;
		char c = *p;
		*p = '\0';
		struct stat st;
		if (mkdir(buf, 0777) != 0 && errno != EEXIST)
			return host->error(ctx, JS_ERR_IO,
					   "cannot create folder %s: %s", buf,
					   strerror(errno));
		if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
			return host->error(ctx, JS_ERR_IO, "%s is not a folder",
					   buf);
		*p = c;
		if (c == '\0')
			break;
	}
	return JS_OK;
}

/* Closes f, written as tmp, and renames it to path: readers see the old
 * file or the new one, never a half-written one. */
static inline int js_out_commit(const js_host *host, js_ctx *ctx, FILE *f,
				const char *tmp, const char *path)
{
	errno = 0;
	int bad = fflush(f) != 0 || ferror(f);
	int we = errno;
	if (fclose(f) != 0 || bad) {
		if (!we)
			we = errno; /* the fclose's own failure */
		remove(tmp);
		return host->error(ctx, JS_ERR_IO, "cannot write %s: %s", tmp,
				   we ? strerror(we) : "write error");
	}
	if (rename(tmp, path) != 0) {
		int e = errno;
		remove(tmp);
		return host->error(ctx, JS_ERR_IO, "cannot rename %s to %s: %s",
				   tmp, path, strerror(e));
	}
	return JS_OK;
}

/* Flushes a file written frame by frame: a crash loses at most the frame
 * being written. */
static inline int js_out_flush(const js_host *host, js_ctx *ctx, FILE *f,
			       const char *path)
{
	errno = 0;
	int bad = fflush(f) != 0;
	int e = errno;
	if (bad || ferror(f))
		return host->error(ctx, JS_ERR_IO, "cannot write %s: %s", path,
				   bad && e ? strerror(e) : "write error");
	return JS_OK;
}

/* Closes a file written frame by frame, writing its last bytes. */
static inline int js_out_close(const js_host *host, js_ctx *ctx, FILE **f,
			       const char *path)
{
	int rc = JS_OK;
	if (*f) {
		int bad = ferror(*f);
		if (fclose(*f) != 0 || bad)
			rc = host->error(ctx, JS_ERR_IO, "closing %s failed",
					 path);
	}
	*f = NULL;
	return rc;
}

#endif
