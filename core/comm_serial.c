/* core/comm_serial.c - the replicated-data layer for one process. */
#include "comm.h"

#include <stdlib.h>
#include <string.h>

/* The size of the job an MPI launcher started this process in: Open MPI's
 * mpirun sets OMPI_COMM_WORLD_SIZE, MPICH's hydra and Slurm's PMI set
 * PMI_SIZE. 1 when neither is set. */
static int launched_size(void)
{
	const char *names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"};
	for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
		const char *v = getenv(names[k]);
		long n = v ? strtol(v, NULL, 10) : 0;
		if (n > 1)
			return n > 1000000 ? 1000000 : (int)n;
	}
	return 1;
}

int js_comm_init(js_comm *c, int *argc, char ***argv)
{
	memset(c, 0, sizeof *c);
	c->size = 1;
	c->world = 1;
	int n = launched_size();
	return n > 1 ? n : 0;
}

int js_comm_split(js_comm *parent, int color, js_comm *out)
{
	memset(out, 0, sizeof *out);
	out->size = 1;
	return 0;
}

void js_comm_free(js_comm *c)
{
	memset(c, 0, sizeof *c);
}

void js_comm_finalize(js_comm *c)
{
	js_comm_free(c);
}

void js_comm_rows(const js_comm *c, size_t n, size_t *lo, size_t *hi)
{
	*lo = 0;
	*hi = n;
}

int js_comm_gather_rows(js_comm *c, double *const *arr, size_t narr, size_t n)
{
	return 0;
}

int js_comm_alltoallv(js_comm *c, const double *send, const int *scount,
		      const int *sdispl, double *recv, const int *rcount,
		      const int *rdispl)
{
	/* one rank: nothing leaves it */
	return 0;
}

int js_comm_any(js_comm *c, int flag)
{
	return flag != 0;
}

int js_comm_bcast(js_comm *c, void *data, size_t n)
{
	return 0;
}

void js_comm_barrier(js_comm *c)
{
}

int js_comm_same_everywhere(js_comm *c, const void *data, size_t n)
{
	return 1;
}

struct js_counter {
	long next;
};

js_counter *js_counter_create(js_comm *c)
{
	return calloc(1, sizeof(js_counter));
}

long js_counter_next(js_counter *k)
{
	return k->next++;
}

void js_counter_free(js_counter *k)
{
	free(k);
}
