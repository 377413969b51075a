#!/usr/bin/python3
"""PeriSIF report generator.

    /usr/bin/python3 reports/perisif_report.py --out REPORT_DIR RUN_DIR_OR_CAMPAIGN_DIR... [--check]

Reads only run directories (perisif, perisif_fem_edge_crack, perisif_fem_kalthoff) and campaign
summaries (summary.json); writes REPORT_DIR/index.html (self-contained: no script, no network),
REPORT_DIR/figures/*.png|svg and REPORT_DIR/summary.md. Needs Debian's python3-matplotlib,
python3-h5py and python3-numpy, which only /usr/bin/python3 sees. See reports/README.md.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from perisif_report.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
