/* A force that calls host functions a force may not call (the per-kind host
 * tables, core/host.c): jet_insert (status returned), note_release (void:
 * the run must stop at the core's next check) or open_output, from create
 * or from accel. Each must end the run with a clear message, exit 2. */
#include <string.h>

#include <jetspin/jetspin.h>

typedef struct misbehave {
	const js_host *host;
	js_ctx *ctx;
	char call[16];
	int in_accel;
} misbehave;

static const js_param_decl params[] = {
    {"call", JS_PT_CHOICE, "jet_insert", JS_DIM_NONE, 0, 0, 0,
     "jet_insert|note_release|open_output", "the forbidden function"},
    {"when", JS_PT_CHOICE, "create", JS_DIM_NONE, 0, 0, 0, "create|accel",
     "where it is called"},
};

static int forbidden_call(misbehave *m)
{
	if (!strcmp(m->call, "jet_insert"))
		return m->host->jet_insert(m->ctx, NULL, 0);
	if (!strcmp(m->call, "open_output")) {
		FILE *f = NULL;
		int resumed = 0;
		return m->host->open_output(m->ctx, "forbidden.txt", &f,
					    &resumed);
	}
	m->host->note_release(m->ctx, 1.0, 0.0, 0.0);
	return JS_OK; /* as a careless plugin would */
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	static misbehave m;
	m.host = host;
	m.ctx = ctx;
	snprintf(m.call, sizeof m.call, "%s", host->param(p, "call")->str);
	*self = &m;
	m.in_accel = !strcmp(host->param(p, "when")->str, "accel");
	return m.in_accel ? JS_OK : forbidden_call(&m);
}

static int when_accel(void *self, const js_eval *ev, js_state_view *d,
		      size_t lo, size_t hi)
{
	misbehave *m = self;
	return m->in_accel ? forbidden_call(m) : JS_OK;
}

static void destroy(void *self)
{
}

static const js_force_ops ops = {
    .create = create,
    .accel = when_accel,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "misbehave",
    .version = "1.0",
    .summary = "calls a host function forces may not call",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
