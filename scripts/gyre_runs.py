"""What the benchmark scripts share: building Gyre, and reading a run's
log (its timer table, its cell count)."""
import os
import re
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
GYRE = os.path.join(ROOT, "build", "gyre")


def build():
    """Build Gyre (scripts/build.sh), quietly."""
    subprocess.run(["bash", os.path.join(ROOT, "scripts", "build.sh")], check=True,
                   stdout=subprocess.DEVNULL)


def timer_split(text):
    """The rows of a run's timer table: (section, calls, seconds, percent)."""
    return re.findall(r"^\| (\S[^|]*?)\s+\|\s+(\d+) \|\s+([\d.e+-]+)s \|\s+([\d.]+)% \|$", text, re.M)


def cell_count(text):
    """The number of cells a run's first line announces."""
    return int(re.search(r"(\d+) cells", text).group(1))
