"""The written replication's formats: every number a reader reads goes
through one of these (thousands separators, percentages, units), and the
subset of Markdown the templates write, as HTML for the report's front page."""
import math
import re
from html import escape as html_escape

def count(n: float | str) -> str:
    """A count with thousands separators: 1,152."""
    return f"{int(round(float(n))):,}"


def pct(share: float | str, digits: int = 1) -> str:
    """A share as a percentage: 0.439 -> 43.9%."""
    return f"{100 * float(share):,.{digits}f}%"


def num(x: float | str, digits: int = 2) -> str:
    """A plain number: 0.64."""
    return f"{float(x):,.{digits}f}"


def mb(megabytes: float | str, digits: int = 1) -> str:
    return f"{float(megabytes):,.{digits}f} MB"


def seconds(s: float | str) -> str:
    """A duration: 12.3 s, 9 min 32 s, 1 h 02 min."""
    s = float(s)
    if round(s, 1) < 60:
        return f"{s:.1f} s"
    if round(s) < 3600:  # rounded to the second first: 1,499.6 s is 25 min 00 s, not 24 min 60 s
        minutes, rest = divmod(round(s), 60)
        return f"{minutes} min {rest:02d} s"
    hours, minutes = divmod(round(s / 60), 60)
    return f"{hours} h {minutes:02d} min"


def episodes(x: float | None) -> str:
    """An episode count, or "never" (NaN: the learner never got there)."""
    return "never" if x is None or (isinstance(x, float) and math.isnan(x)) else count(x)


def notation(text: str) -> str:
    """One notation for Q(λ) in prose (the tables' text may spell it out)."""
    return str(text).replace("Q(lambda)", "Q(λ)").replace("qlambda", "Q(λ)")


def separators(text: str) -> str:
    """Thousands separators on the long integers of a table's text cell."""
    return re.sub(r"(?<![\d.,])\d{4,}(?![\d.,])", lambda m: f"{int(m.group()):,}", str(text))


def oneline(text: str) -> str:
    """A paragraph on one line (a list item's reason)."""
    return " ".join(str(text).split())


def code(text: object) -> str:
    """An option's name as code: `q`."""
    return f"`{text}`"


FILTERS = {"separators": separators, "oneline": oneline, "code": code, "count": count, "pct": pct, "num": num, "mb": mb, "seconds": seconds, "episodes": episodes,
           "notation": notation}

# --- the templates and what they render ----------------------------------

# results/docs/<name> <- workflow/templates/<name>.j2; make docs copies each to its place

# --- the article as the report's front page: the Markdown the templates write, as HTML

_INLINE = [(re.compile(r"`([^`]+)`"), r"<code>\1</code>"), (re.compile(r"\*\*([^*]+)\*\*"), r"<strong>\1</strong>"),
           (re.compile(r"(?<![\w*])\*([^*]+)\*(?![\w*])"), r"<em>\1</em>"),
           (re.compile(r"\[([^\]]+)\]\(([^)]+)\)"), r'<a href="\2">\1</a>')]


_TEXT_ONLY = (re.compile(r"\[([^\]]+)\]\(([^)]+)\)"), r"\1")  # on paper a link is its words


def _inline(text: str, links: bool = True) -> str:
    text = html_escape(text, quote=False)
    for pattern, replacement in _INLINE[:-1] + [_INLINE[-1] if links else _TEXT_ONLY]:
        text = pattern.sub(replacement, text)
    return text


IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)]+)\)$")


def _figure(line: str, images: dict[str, str], links: bool = True) -> str:
    """A figure on a line of its own, `![caption](src)`: the image (its data
    URI or path from `images`, else `src`) over its caption."""
    alt, src = IMAGE.match(line.strip()).groups()
    return (f'<figure><img src="{html_escape(images.get(src, src))}" alt="{html_escape(alt)}">'
            f"<figcaption>{_inline(alt, links)}</figcaption></figure>")


def html(markdown: str, images: dict[str, str] | None = None, links: bool = True) -> str:
    """The subset of Markdown the templates write (headings, paragraphs, lists,
    pipe tables, quotes, figures on a line of their own, bold, emphasis, code,
    links) as HTML; nothing else is meant.  `images` maps a figure's `src` to
    what the page loads instead (a data URI: the page carries its figures);
    `links=False` (on paper) shows a link as its words alone."""
    out, block = [], []
    images = images or {}
    markdown = re.sub(r"<!--.*?-->\n?", "", markdown)  # markers for `make docs`, not text

    def flush():
        if not block:
            return
        if block[0].startswith("|"):
            rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in block if "---" not in line]
            out.append("<table>" + "".join(
                "<tr>" + "".join(f"<{t}>{_inline(c, links)}</{t}>" for c in row) + "</tr>"
                for k, row in enumerate(rows) for t in ["th" if k == 0 else "td"]) + "</table>")
        elif block[0].startswith("- "):
            items = []
            for line in block:
                if line.startswith("- "):
                    items.append(line[2:])
                else:
                    items[-1] += " " + line.strip()
            out.append("<ul>" + "".join(f"<li>{_inline(i, links)}</li>" for i in items) + "</ul>")
        elif block[0].startswith("> "):
            out.append(f"<blockquote>{_inline(' '.join(line[2:] for line in block), links)}</blockquote>")
        elif IMAGE.match(block[0].strip()):
            out.extend(_figure(line, images, links) for line in block)
        else:
            out.append(f"<p>{_inline(' '.join(block), links)}</p>")
        block.clear()

    for line in markdown.splitlines():
        heading = re.match(r"(#{1,4}) (.*)", line)
        if heading:
            flush()
            level = len(heading.group(1))
            out.append(f"<h{level}>{_inline(heading.group(2), links)}</h{level}>")
        elif not line.strip():
            flush()
        else:
            block.append(line)
    flush()
    return "\n".join(out) + "\n"


# the article on paper (results/article.pdf): A4, a serif text face, figures
# the width of the text, a table or figure never split across pages
PRINT_CSS = """
@page { size: A4; margin: 22mm 20mm; }
body { font-family: "DejaVu Serif", Georgia, serif; font-size: 10pt; line-height: 1.4; }
h1 { font-size: 17pt; } h2 { font-size: 13pt; margin-top: 1.4em; } h3 { font-size: 11pt; }
h2, h3 { break-after: avoid; }
table { border-collapse: collapse; font-size: 8pt; margin: 0.6em 0; break-inside: avoid; }
td, th { border-bottom: 0.5pt solid #999; padding: 2pt 4pt; text-align: left; vertical-align: top; }
code { font-size: 8.5pt; }
blockquote { margin: 0.5em 2em; font-style: italic; }
figure { margin: 0.8em 0; break-inside: avoid; text-align: center; }
figure img { max-width: 100%; max-height: 120mm; }
figcaption { font-size: 8.5pt; text-align: left; margin-top: 0.3em; }
"""


def page(body: str, title: str) -> str:
    """A whole HTML document around `body`, typeset for printing."""
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{html_escape(title)}</title>'
            f"<style>{PRINT_CSS}</style></head><body>\n{body}</body></html>\n")
