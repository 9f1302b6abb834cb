/* core/comm.h - the replicated-data layer: every rank holds the whole jet,
 * computes the rows of its own contiguous block, and the blocks are gathered
 * so that every rank ends each evaluation with the same bits.
 * comm_serial.c and comm_mpi.c implement it; nothing else calls MPI.
 */
#ifndef JS_CORE_COMM_H
#define JS_CORE_COMM_H

#include <stddef.h>

typedef struct js_comm {
	int rank, size;
	int world;  /* 1 for MPI_COMM_WORLD (not freed) */
	void *impl; /* MPI communicator, or NULL */
	int *counts, *displs;
	size_t cap;
	double *buf;
	size_t bufcap;
} js_comm;

/* Starts the layer. Returns 0, -1 when MPI cannot start, or, in the serial
 * build, the number of processes (> 1) an MPI launcher says it started:
 * they would all write the same files, so the caller must refuse to run. */
int js_comm_init(js_comm *c, int *argc, char ***argv);
void js_comm_finalize(js_comm *c);

/* Splits c into groups by color (sweeps: one group per running case). */
int js_comm_split(js_comm *parent, int color, js_comm *out);
void js_comm_free(js_comm *c);
void js_comm_barrier(js_comm *c);

/* A shared counter: every call on any rank returns the next integer from
 * 0, once each (dynamic hand-out of sweep cases). Collective create/free. */
typedef struct js_counter js_counter;
js_counter *js_counter_create(js_comm *c);
long js_counter_next(js_counter *k);
void js_counter_free(js_counter *k);

/* This rank's contiguous rows [lo, hi) of n rows: whole pair-tile blocks
 * (js_rows of jetspin/comm.h), the boundaries depending only on n and the
 * number of ranks. */
void js_comm_rows(const js_comm *c, size_t n, size_t *lo, size_t *hi);

/* Gathers every rank's block of each of the narr arrays (n rows each) so
 * that all ranks hold all rows. Returns 0 or a negative status. */
int js_comm_gather_rows(js_comm *c, double *const *arr, size_t narr, size_t n);

/* Every rank sends scount[r] doubles from send + sdispl[r] to rank r and
 * receives rcount[r] from it at recv + rdispl[r] (MPI_Alltoallv; the pair
 * tiles' partials). Returns 0 or -1. */
int js_comm_alltoallv(js_comm *c, const double *send, const int *scount,
		      const int *sdispl, double *recv, const int *rcount,
		      const int *rdispl);

/* Logical OR of a flag over ranks (errors on any rank stop all ranks). */
int js_comm_any(js_comm *c, int flag);

/* Broadcasts n bytes from rank 0. */
int js_comm_bcast(js_comm *c, void *data, size_t n);

/* 64-bit hash of a buffer, equal on all ranks iff the buffers are. */
int js_comm_same_everywhere(js_comm *c, const void *data, size_t n);

#endif
