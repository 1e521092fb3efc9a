"""Run one ``mifluid`` command line for a rule (its ``params.command``), e.g. a refinement.

By hand this is ``mifluid ARGS...``; the rule gives the words so that Snakemake's own Python
runs the command and its output goes to the rule's log.
"""

import sys

from mifluid.apps import workflow
from mifluid.apps.cli import main


def rule_arguments(snakemake):
    """The command line of the job: the rule's ``params.command``."""
    return snakemake.params.command


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))
