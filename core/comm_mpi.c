/* core/comm_mpi.c - the replicated-data layer over an MPI communicator
 * (MPI_COMM_WORLD, or a group of it for parameter sweeps).
 *
 * Each rank computes the full derivative of its own contiguous rows; one
 * MPI_Allgatherv per array joins them. Every row is summed by exactly one
 * rank in one order, so the result is bitwise independent of the number of
 * ranks.
 *
 * A process that no MPI launcher started (no mpirun, srun or hydra
 * variable in its environment) does not start MPI at all: it is one rank,
 * impl is NULL and every call below is the one-process one. An Open MPI
 * singleton MPI_Init costs 0.6 s of wall time, paid by every command
 * (--version, a config error, a 1-ms case) and every test.
 */
#include "comm.h"

#include "jetspin/comm.h"

#include <mpi.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* whether an MPI launcher started this process: Open MPI's mpirun,
 * MPICH's hydra, Slurm's srun (PMI or PMIx) set one of these */
static int launched(void)
{
	const char *names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK",
			       "PMIX_RANK"};
	for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
		if (getenv(names[k]))
			return 1;
	return 0;
}

static int alone(const js_comm *c)
{
	return c->impl == NULL;
}

static int setup_alone(js_comm *c)
{
	c->size = 1;
	c->counts = calloc(1, sizeof *c->counts);
	c->displs = calloc(1, sizeof *c->displs);
	return (c->counts && c->displs) ? 0 : -1;
}

static MPI_Comm mpi(const js_comm *c)
{
	return *(const MPI_Comm *)c->impl;
}

static int setup(js_comm *c, MPI_Comm comm)
{
	MPI_Comm *h = malloc(sizeof *h);
	if (!h)
		return -1;
	*h = comm;
	c->impl = h;
	MPI_Comm_rank(comm, &c->rank);
	MPI_Comm_size(comm, &c->size);
	c->counts = calloc((size_t)c->size, sizeof *c->counts);
	c->displs = calloc((size_t)c->size, sizeof *c->displs);
	return (c->counts && c->displs) ? 0 : -1;
}

int js_comm_init(js_comm *c, int *argc, char ***argv)
{
	memset(c, 0, sizeof *c);
	int inited = 0;
	MPI_Initialized(&inited);
	c->world = 1;
	if (!inited && !launched())
		return setup_alone(c);
	if (!inited && MPI_Init(argc, argv) != MPI_SUCCESS)
		return -1;
	return setup(c, MPI_COMM_WORLD);
}

int js_comm_split(js_comm *parent, int color, js_comm *out)
{
	memset(out, 0, sizeof *out);
	if (alone(parent))
		return setup_alone(out);
	MPI_Comm sub;
	if (MPI_Comm_split(mpi(parent), color, parent->rank, &sub) !=
	    MPI_SUCCESS)
		return -1;
	return setup(out, sub);
}

void js_comm_free(js_comm *c)
{
	if (c->impl && !c->world) {
		MPI_Comm h = mpi(c);
		MPI_Comm_free(&h);
	}
	free(c->impl);
	free(c->counts);
	free(c->displs);
	free(c->buf);
	memset(c, 0, sizeof *c);
}

void js_comm_finalize(js_comm *c)
{
	js_comm_free(c);
	int inited = 0, fin = 0;
	MPI_Initialized(&inited);
	MPI_Finalized(&fin);
	if (inited && !fin)
		MPI_Finalize();
}

void js_comm_rows(const js_comm *c, size_t n, size_t *lo, size_t *hi)
{
	js_rows(n, c->size, c->rank, lo, hi);
}

int js_comm_gather_rows(js_comm *c, double *const *arr, size_t narr, size_t n)
{
	if (c->size == 1 || narr == 0)
		return 0;
	/* One collective for all the arrays (their latency, not their size,
	 * is the cost at a few thousand beads): rank r's rows of every array
	 * are packed together at narr * lo_r. Moving data only: the bits are
	 * those of one Allgatherv per array. */
	size_t need = narr * n;
	if (need > c->bufcap) {
		double *b = realloc(c->buf, (need + need / 2) * sizeof *b);
		if (!b)
			return -1;
		c->buf = b;
		c->bufcap = need + need / 2;
	}
	size_t mlo = 0, mhi = 0;
	for (int r = 0; r < c->size; r++) {
		size_t lo, hi;
		js_rows(n, c->size, r, &lo, &hi);
		c->counts[r] = (int)(narr * (hi - lo));
		c->displs[r] = (int)(narr * lo);
		if (r == c->rank)
			mlo = lo, mhi = hi;
	}
	for (size_t a = 0; a < narr; a++)
		memcpy(c->buf + narr * mlo + a * (mhi - mlo), arr[a] + mlo,
		       (mhi - mlo) * sizeof(double));
	if (MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, c->buf,
			   c->counts, c->displs, MPI_DOUBLE,
			   mpi(c)) != MPI_SUCCESS)
		return -1;
	for (int r = 0; r < c->size; r++) {
		size_t lo, hi;
		js_rows(n, c->size, r, &lo, &hi);
		if (r == c->rank)
			continue;
		for (size_t a = 0; a < narr; a++)
			memcpy(arr[a] + lo, c->buf + narr * lo + a * (hi - lo),
			       (hi - lo) * sizeof(double));
	}
	return 0;
}

int js_comm_alltoallv(js_comm *c, const double *send, const int *scount,
		      const int *sdispl, double *recv, const int *rcount,
		      const int *rdispl)
{
	if (alone(c)) { /* what MPI_Alltoallv does on one rank */
		memcpy(recv + rdispl[0], send + sdispl[0],
		       (size_t)scount[0] * sizeof *send);
		return 0;
	}
	return MPI_Alltoallv(send, scount, sdispl, MPI_DOUBLE, recv, rcount,
			     rdispl, MPI_DOUBLE, mpi(c)) == MPI_SUCCESS
		   ? 0
		   : -1;
}

int js_comm_any(js_comm *c, int flag)
{
	int in = flag != 0, out = 0;
	if (alone(c))
		return in;
	MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, mpi(c));
	return out;
}

int js_comm_bcast(js_comm *c, void *data, size_t n)
{
	if (alone(c))
		return 0;
	return MPI_Bcast(data, (int)n, MPI_BYTE, 0, mpi(c)) == MPI_SUCCESS ? 0
									   : -1;
}

void js_comm_barrier(js_comm *c)
{
	if (!alone(c))
		MPI_Barrier(mpi(c));
}

int js_comm_same_everywhere(js_comm *c, const void *data, size_t n)
{
	const unsigned char *p = data;
	uint64_t h = 1469598103934665603ull; /* FNV-1a */
	for (size_t i = 0; i < n; i++)
		h = (h ^ p[i]) * 1099511628211ull;
	uint64_t mn = 0, mx = 0;
	if (alone(c))
		return 1;
	MPI_Allreduce(&h, &mn, 1, MPI_UINT64_T, MPI_MIN, mpi(c));
	MPI_Allreduce(&h, &mx, 1, MPI_UINT64_T, MPI_MAX, mpi(c));
	return mn == mx;
}

/* A work counter on rank 0 of c, advanced with an atomic fetch-and-add, so
 * that groups take the next case as soon as they are free. */
struct js_counter {
	MPI_Win win;
	long *base;
	long next; /* one process without MPI: the counter itself */
	int alone;
};

js_counter *js_counter_create(js_comm *c)
{
	js_counter *k = calloc(1, sizeof *k);
	if (!k)
		return NULL;
	k->alone = alone(c);
	if (k->alone)
		return k;
	MPI_Aint size = c->rank == 0 ? (MPI_Aint)sizeof(long) : 0;
	if (MPI_Win_allocate(size, sizeof(long), MPI_INFO_NULL, mpi(c),
			     &k->base, &k->win) != MPI_SUCCESS) {
		free(k);
		return NULL;
	}
	if (c->rank == 0)
		*k->base = 0;
	MPI_Barrier(mpi(c));
	return k;
}

long js_counter_next(js_counter *k)
{
	long one = 1, got = 0;
	if (k->alone)
		return k->next++;
	MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, k->win);
	MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, k->win);
	MPI_Win_unlock(0, k->win);
	return got;
}

void js_counter_free(js_counter *k)
{
	if (!k)
		return;
	if (!k->alone)
		MPI_Win_free(&k->win);
	free(k);
}
