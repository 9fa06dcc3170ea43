"""The generated blocks of a document: the text between <!-- BEGIN name --> and <!-- END name -->,
rewritten by make-results.py, make-study.py and make-robustness.py from what the programs print."""
import re


class MissingBlock(Exception):
    pass


def replace_block(text, name, body):
    """text with block `name` holding body; MissingBlock when the document has no such block."""
    pat = re.compile(r"(<!-- BEGIN %s -->\n)(.*?)(<!-- END %s -->)" % (re.escape(name), re.escape(name)), re.S)
    if not pat.search(text):
        raise MissingBlock(name)
    return pat.sub(lambda m: m.group(1) + body + m.group(3), text)
