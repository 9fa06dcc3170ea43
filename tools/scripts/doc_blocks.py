"""The generated blocks of a document: the text between <!-- BEGIN name --> and <!-- END name -->,
rewritten by make-results.py, make-study.py and make-robustness.py from what the programs print."""
import re
import sys


class MissingBlock(Exception):
    pass


def replace_block(text, name, body):
    """text with block `name` holding body; MissingBlock when the document has no such block."""
    pat = re.compile(r"(<!-- BEGIN %s -->\n)(.*?)(<!-- END %s -->)" % (re.escape(name), re.escape(name)), re.S)
    if not pat.search(text):
        raise MissingBlock(name)
    return pat.sub(lambda m: m.group(1) + body + m.group(3), text)


def check_or_write(path, old, new, check, script, source):
    """--check: 0 when the document is already `new`, else 1 with a message naming `script`;
    otherwise writes `new` and returns 0. `source` says what the blocks come from."""
    name = "docs/" + path.replace("\\", "/").split("/docs/")[-1]
    if check:
        if new != old:
            print("%s: %s differs from what %s prints now; run tools/scripts/%s --sim ..."
                  % (script, name, source, script), file=sys.stderr)
            return 1
        print("%s matches %s" % (name, source))
        return 0
    with open(path, "w") as f:
        f.write(new)
    return 0
