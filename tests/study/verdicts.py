"""What the script tests of tests/study share: each check prints its verdict, and the
script's exit code says whether any failed."""
import sys

failures = []


def check(condition, what):
    print(("ok " if condition else "FAILED ") + what)
    if not condition:
        failures.append(what)


def finish():
    sys.exit(1 if failures else 0)
