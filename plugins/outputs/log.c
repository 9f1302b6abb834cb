/* log - the terminal table of the `print list` keys, one row per print
 * time, the header repeated every 100 rows as the original does. */
#include <stdio.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "table.h"

static const js_param_decl params[] = {
    {"keys", JS_PT_LIST, NULL, JS_DIM_NONE, 0, 0, 0, NULL,
     "print keys of the columns (the manual's output table); with "
     "several jets KEY.J is jet J's key (x.2, n.3) and KEY all jets' "
     "(docs/config.md \"Print keys of several jets\")"},
    JS_TABLE_DIGITS("10"),
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	js_table *t = calloc(1, sizeof *t);
	if (!t)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = t;
	return js_table_init(t, host, ctx, p);
}

static int write_row(void *self, const js_jet *jet)
{
	js_table *t = self;
	FILE *out = t->host->log_stream(t->ctx);
	if (!out)
		return JS_OK; /* not the root rank */
	if (t->rows % 100 == 0)
		js_table_header(t, out);
	return js_table_row(t, out, "the standard output", jet);
}

static void destroy(void *self)
{
	js_table *t = self;
	if (t)
		js_table_free(t);
	free(t);
}

static const js_output_ops ops = {
    .create = create,
    .write = write_row,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_OUTPUT,
    .name = "log",
    .version = "1.0",
    .summary = "terminal table of print keys at every print time",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
