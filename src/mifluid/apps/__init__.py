"""The applications: the ``mifluid`` command line and the interactive player."""
