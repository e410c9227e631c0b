"""Published figures from doc/reference/ (each table cites its source)."""
import os

directory = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "doc",
                         "reference")


def reference(table, name):
    """The value of quantity `name` in a `quantity,value,unit` table of doc/reference/."""
    with open(os.path.join(directory, table)) as f:
        for line in f:
            fields = line.strip().split(",")
            if fields[0] == name:
                return float(fields[1])
    raise KeyError("%s has no %s" % (table, name))
