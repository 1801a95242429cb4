"""``rwbr up``: options (``options``), node processes and their supervision (``processes``), the
monitor node (``monitor``), the summary (``summary``), the run itself (``run``), and the
command line (``cli``)."""
