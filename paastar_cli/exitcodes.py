"""Exit codes, as linters use them (sqlfluff, yamllint)."""

EXIT_OK = 0  # nothing fails the run / a traversable path exists
EXIT_FAIL = 1  # a finding fails the run / no traversable path
EXIT_ERROR = 2  # bad input or usage
EXIT_INTERNAL = 3  # a bug in paastar (an unexpected exception): never read as a finding
