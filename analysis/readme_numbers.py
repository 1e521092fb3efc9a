"""The numbers the README quotes from the main job's results, beside those results
(mifluid.study.quoted, docs/quoted_numbers.yaml): writes OUT (Markdown) and prints its summary.

    python analysis/readme_numbers.py results/readme_numbers.md --results results
"""

import argparse
import pathlib
import sys

from mifluid.apps import workflow
from mifluid.io.atomic import write_text
from mifluid.study import quoted


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path, help="the Markdown table to write")
    parser.add_argument("--results", type=pathlib.Path, default=pathlib.Path("results"))
    parser.add_argument("--readme", type=pathlib.Path, default=quoted.ROOT / "README.md")
    parser.add_argument("--quotes", type=pathlib.Path, default=quoted.QUOTES_FILE)
    args = parser.parse_args(argv)
    rows = quoted.check_readme(args.readme.read_text(), quoted.read_quotes(args.quotes),
                               lambda quote: quoted.result_values(args.results, quote))
    text = quoted.report(rows)
    write_text(text, args.output)
    print(text.splitlines()[0])
    return 0


def rule_arguments(snakemake):
    """The command line of the ``readme_numbers`` job."""
    return [snakemake.output[0], "--results", snakemake.params.results,
            "--readme", snakemake.input.readme, "--quotes", snakemake.input.quotes]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))
