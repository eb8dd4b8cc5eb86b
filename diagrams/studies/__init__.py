"""Design studies on Dask: a study file (``study_file``) expanded into
points (``points``), each run a Dask task (``study_jobs``), a margin search
(``margin``), the table of runs (``study_table``) and its plots
(``study_plots``), driven by ``study_run``; the built-in study files are the
YAML files beside these modules."""
