"""The jobs that are not walks: the pattern generators on a scenario
(``pattern_job``: ``zmpwalk pattern`` and ``compare``) and a robot file's
report (``robot_report``: ``zmpwalk robot``)."""
