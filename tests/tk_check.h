/* tests/tk_check.h - the test kit as the C unit tests use it: a kit made
 * from INI text with the built plugins of a build tree loaded by name, and
 * an instance of a section, each failure counted by CHECK (check.h, which
 * must come first) with the kit's own message. */
#ifndef JS_TESTS_TK_CHECK_H
#define JS_TESTS_TK_CHECK_H

#include <stdio.h>

#include <jetspin/testkit.h>

/* A kit from `ini` with BINDIR/plugins/js_NAME.so loaded for each name of
 * the NULL-terminated `names` (NULL: none); NULL after a failed CHECK. */
static js_tk *tk_kit(const char *bindir, const char *ini,
		     const char *const *names)
{
	js_tk *tk = NULL;
	int rc = js_tk_create(&tk, ini);
	for (size_t k = 0; rc == JS_OK && names && names[k]; k++) {
		char path[4096];
		snprintf(path, sizeof path, "%s/plugins/js_%s.so", bindir,
			 names[k]);
		rc = js_tk_load(tk, path);
	}
	CHECK(rc == JS_OK, "kit: %s", js_tk_error(tk));
	if (rc == JS_OK)
		return tk;
	js_tk_free(tk);
	return NULL;
}

/* The instance of [section] with `params` over its lines; NULL after a
 * failed CHECK. */
static js_ctx *tk_instance(js_tk *tk, const char *section, const char *params)
{
	js_ctx *c = NULL;
	int rc = js_tk_plugin(tk, section, params, &c);
	CHECK(rc == JS_OK && c, "[%s]: %s", section, js_tk_error(tk));
	return rc == JS_OK ? c : NULL;
}

#endif
