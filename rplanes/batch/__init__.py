"""`rplanes batch`: many tasks from one YAML file, on local processes or a Dask cluster."""
