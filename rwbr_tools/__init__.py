"""Command-line tools of rwbr: the ``rwbr`` console script and its subcommands."""
