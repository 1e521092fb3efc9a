"""Record the verdicts of a workflow run as the phenomenon suite's expectations.

Reads the criteria of every variant of the config's profile (each of its seeds,
``RESULTS/criteria/EXPERIMENT/VARIANT/seedN.json``) and writes, for each claimed
phenomenon, the verdict the seeds gave together (present, absent, in some seeds, outside
regime, run failed: mifluid.study.phenomena) to EXPECTED under the profile's name; the
other profiles recorded there are kept. ``pytest -m phenomena`` then asserts
them, so a change to a model and its new expectations are one reviewed diff:

    snakemake --cores 2 && python analysis/expected.py      # then git diff config/expected.yaml
"""

import argparse
import pathlib
import sys

import yaml

from mifluid.errors import MifluidError
from mifluid.io.atomic import write_text
from mifluid.study.phenomena import expected_document

HEADER = """\
# The verdicts the phenomenon suite expects (pytest -m phenomena; make phenomena): per
# profile, experiment, variant and claimed phenomenon, what its seeds show together: present,
# absent, in some seeds (present in some, absent in the others), outside regime (its target
# regime bounds the phenomenon and the measured one misses it) or run failed. Recorded from a
# workflow run by analysis/expected.py, never by hand: a change here is a change of what a
# model does, to be reviewed with the change that made it.
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", type=pathlib.Path, default=pathlib.Path("config/config.yaml"),
                        help="the workflow's config (default: %(default)s)")
    parser.add_argument("--profile", help="the profile the run used (default: the config's)")
    parser.add_argument("--results", type=pathlib.Path, default=pathlib.Path("results"),
                        help="the run's results folder (default: %(default)s)")
    parser.add_argument("-o", "--output", type=pathlib.Path,
                        default=pathlib.Path("config/expected.yaml"),
                        help="the expectations file, updated in place (default: %(default)s)")
    args = parser.parse_args(argv)
    try:
        config = yaml.safe_load(args.config.read_text())
        if args.profile is not None:
            config["profile"] = args.profile
        document = yaml.safe_load(args.output.read_text()) if args.output.exists() else {}
        document.update(expected_document(config, args.results, root=args.config.parent.parent))
    except (OSError, MifluidError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    write_text(HEADER + yaml.safe_dump(document, sort_keys=False, allow_unicode=True),
               args.output)
    count = sum(len(v) for e in document[config["profile"]].values() for v in e.values())
    print(f"{args.output}: {count} verdicts of the {config['profile']} profile")
    return 0


if __name__ == "__main__":
    sys.exit(main())
