"""Independent pieces of work in worker processes or on Dask, into a resumable JSON Lines file."""
