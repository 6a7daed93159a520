"""The document: the text between `<!-- generated: KEY -->` and `<!-- end -->` replaced by
the report's section KEY, everything else left as it is (rewrite); or a whole page (write)."""

import os
import re
import tempfile

from .common import PROG, ReportError

MARKER = re.compile(r"(<!-- generated: ([A-Za-z0-9_.-]+) -->\n)(.*?)(<!-- end -->)", re.S)


def rewrite(doc, sections):
    try:
        with open(doc, encoding="utf-8") as f:
            text = f.read()
    except OSError as exc:
        raise ReportError(f"{doc}: cannot read ({exc.strerror or exc})")
    found = []

    def sub(m):
        key = m.group(2)
        found.append(key)
        if key not in sections:
            raise ReportError(f"{doc}: generated section '{key}' has no generator in {PROG}")
        return m.group(1) + sections[key].rstrip("\n") + "\n" + m.group(4)

    new = MARKER.sub(sub, text)
    missing = sorted(set(sections) - set(found))
    if missing:
        raise ReportError(f"{doc}: no markers for generated section(s) {', '.join(missing)} "
                          "(<!-- generated: KEY --> ... <!-- end -->)")
    dup = sorted({k for k in found if found.count(k) > 1})
    if dup:
        raise ReportError(f"{doc}: generated section(s) {', '.join(dup)} appear more than once")
    if new == text:
        return False
    write(doc, new)
    return True


def write(doc, text):
    """doc's new text, written under a temporary name beside it and renamed when complete."""
    d = os.path.dirname(os.path.abspath(doc))
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(doc)}.", suffix=".tmp", dir=d)
    except OSError as exc:
        raise ReportError(f"{doc}: cannot write ({exc.strerror or exc})")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, doc)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise ReportError(f"{doc}: cannot write ({exc.strerror or exc})")

