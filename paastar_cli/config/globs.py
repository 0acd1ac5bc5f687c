"""Override globs: ``files = "levels/**/*.txt"`` as a regular expression over relative paths.

``*`` and ``?`` stay within a folder, ``**`` crosses folders; ``[abc]``/``[!abc]`` are
character classes. (A pattern without ``/`` matching the file name in any folder is decided by
:meth:`paastar_cli.config.reader.Override.matches`.)
"""

from __future__ import annotations

import re


def glob_regex(pattern: str) -> re.Pattern[str]:
    """A ``files`` glob as a regular expression over ``/``-separated relative paths.

    >>> one = glob_regex("levels/*.txt")
    >>> bool(one.match("levels/a.txt")), bool(one.match("levels/w/a.txt"))
    (True, False)
    >>> bool(glob_regex("levels/**/*.txt").match("levels/a.txt"))
    True
    >>> bool(glob_regex("**/w/*").match("x/y/w/a.png"))
    True
    """
    out: list[str] = []
    i = 0
    while i < len(pattern):
        c = pattern[i]
        if pattern.startswith("**/", i):
            out.append("(?:.*/)?")
            i += 3
            continue
        if pattern.startswith("**", i):
            out.append(".*")
            i += 2
            continue
        if c == "*":
            out.append("[^/]*")
        elif c == "?":
            out.append("[^/]")
        elif c == "[" and "]" in pattern[i + 2 :]:
            j = pattern.index("]", i + 2)
            body = pattern[i + 1 : j]
            if body.startswith("!"):
                body = "^" + body[1:]
            out.append("[" + body.replace("\\", "\\\\") + "]")
            i = j + 1
            continue
        else:
            out.append(re.escape(c))
        i += 1
    return re.compile("".join(out) + r"\Z")
