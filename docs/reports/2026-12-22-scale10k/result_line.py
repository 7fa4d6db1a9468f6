"""A marrt result line without its paths: the one reader of the ladder scripts."""
import json, os


def result_line(path):
    """A result line without its paths, read from its head and tail: at 8000 agents under
    0.8 a line can be gigabytes, too many for Python's objects."""
    size = os.path.getsize(path)
    with open(path) as f:
        if size < 1 << 20:
            return json.load(f)
        head = f.read(1 << 16)
        f.seek(size - (1 << 20))
        tail = f.read()
    i, j = head.find('"paths":[['), tail.rfind("]]]")
    if i < 0 or j < 0:
        raise ValueError(path)
    return json.loads(head[:i].rstrip(",") + tail[j + 3:])
