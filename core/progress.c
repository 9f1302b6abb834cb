/* core/progress.c - the terminal's progress line: one line on stderr,
 * redrawn in place, cleared before anything else reaches the terminal and
 * absent when stderr is not a terminal (run->progress is then 0). The time
 * left comes from the rate measured over the last few seconds, not from
 * the run's mean: the cost of a step grows with the bead count, so the
 * mean rate of the first seconds promises far too early an end. */
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "run.h"

/* seconds of wall time between redraws, and the span the rate is measured
 * over (the ring holds one sample per redraw) */
#define JS_PROGRESS_EVERY 0.5
#define JS_PROGRESS_SPAN  10.0

void js_progress_start(js_run *r)
{
	js_progress *p = &r->prog;
	memset(p->wall, 0, sizeof p->wall);
	p->head = p->count = 0;
	p->shown = 0;
	p->last = 0.0;
}

void js_progress_clear(js_run *r)
{
	if (!r->progress || !r->prog.shown)
		return;
	fputs("\r\033[K", stderr);
	fflush(stderr);
	r->prog.shown = 0;
}

static int term_width(void)
{
	struct winsize ws;
	if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20)
		return ws.ws_col;
	return 80;
}

/* The oldest sample not older than the span: the measured rate is the
 * jet time gained since then per second of wall time. */
static double recent_rate(const js_progress *p, double now, double t)
{
	for (int k = p->count; k > 0; k--) {
		int i = (p->head - k + JS_PROGRESS_RING) % JS_PROGRESS_RING;
		if (now - p->wall[i] <= JS_PROGRESS_SPAN && now > p->wall[i] &&
		    t > p->t[i])
			return (t - p->t[i]) / (now - p->wall[i]);
	}
	return 0.0;
}

static void format_eta(char *buf, size_t n, double s)
{
	if (!(s >= 0.0) || s > 8.64e6)
		snprintf(buf, n, "ETA --");
	else if (s < 60.0)
		snprintf(buf, n, "ETA %.0f s", s);
	else if (s < 3600.0)
		snprintf(buf, n, "ETA %dm%02ds", (int)(s / 60.0), (int)s % 60);
	else
		snprintf(buf, n, "ETA %dh%02dm", (int)(s / 3600.0),
			 ((int)s % 3600) / 60);
}

void js_progress_update(js_run *r, int force)
{
	if (!r->progress)
		return;
	js_progress *p = &r->prog;
	double now = js_wall_seconds();
	if (!force && now - p->last < JS_PROGRESS_EVERY)
		return;
	const js_jet *j = &r->jet;
	double rate = recent_rate(p, now, j->t);
	if (!force || p->count == 0) {
		p->last = now;
		p->wall[p->head] = now;
		p->t[p->head] = j->t;
		p->head = (p->head + 1) % JS_PROGRESS_RING;
		if (p->count < JS_PROGRESS_RING)
			p->count++;
	}
	double done = r->t_end > 0 ? j->t / r->t_end : 1.0;
	char eta[32];
	format_eta(eta, sizeof eta, rate > 0 ? (r->t_end - j->t) / rate : -1);
	char tail[160];
	int nt =
	    snprintf(tail, sizeof tail, " %5.1f%%  t = %.4g s  %zu beads  %s",
		     100.0 * done, j->t * r->units.t0, j->n - 1, eta);
	int width = term_width() - 1, bar = width - nt - 2;
	if (bar > 30)
		bar = 30;
	char line[512];
	int k = 0;
	if (bar >= 5) {
		int fill = (int)(done * bar + 0.5);
		line[k++] = '[';
		for (int i = 0; i < bar; i++)
			line[k++] = i < fill ? '#' : '.';
		line[k++] = ']';
	}
	snprintf(line + k, sizeof line - (size_t)k, "%s", tail);
	line[width < (int)sizeof line ? width : (int)sizeof line - 1] = 0;
	fprintf(stderr, "\r\033[K%s", line);
	fflush(stderr);
	p->shown = 1;
}

FILE *js_run_warn_stream(js_run *r)
{
	js_progress_clear(r);
	return r->warn ? r->warn : r->log;
}
