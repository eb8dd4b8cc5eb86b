"""The ``zmpwalk`` command line: the parser and its exit statuses
(``main``), the help texts (``help``), what the flags mean for each job's
options (``flags``) and what each command runs (``commands``). Library code
never imports this package."""
