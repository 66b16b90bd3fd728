"""The article on paper: its Markdown as a printable HTML page (figures
loaded from their files), printed to PDF by headless Chromium, the browser
the tests already use.  The PDF repeats byte for byte: Chromium stamps the
time it printed in two dates, which are set to a fixed one."""
import base64
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from pqrep import artefacts, formats, layout

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
# Skia's dates, D:YYYYMMDDHHmmSS+HH'mm', replaced by one of the same length (the
# cross-reference table's byte offsets stay right)
DATES = re.compile(rb"/(CreationDate|ModDate) \(D:\d{14}[+-Z]\d{2}'\d{2}'\)")
FIXED = b"D:20000101000000+00'00'"


def browser(out: str | Path) -> str:
    """The Chromium to print `out` with, or one line saying how to get one."""
    for name in BROWSERS:
        if path := shutil.which(name):
            return path
    raise artefacts.ArtefactError(f"{out}: no chromium on PATH to print it with "
                                  "(Debian: apt-get install chromium; `make browser` does it as root)")


def fixed_dates(data: bytes) -> bytes:
    return DATES.sub(lambda m: b"/" + m.group(1) + b" (" + FIXED + b")", data)


def pdf(markdown_path: str | Path, images: dict[str, str], out: str | Path) -> None:
    """Print the Markdown at `markdown_path` to the PDF `out`; `images` maps
    each figure link of the Markdown to its file."""
    text = Path(markdown_path).read_text()
    title = text.splitlines()[0].lstrip("# ") if text else "article"
    uris = {link: Path(path).resolve().as_uri() for link, path in images.items() if link in text}
    missing = [link for link in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text) if link not in uris]
    if missing:
        raise artefacts.ArtefactError(f"{markdown_path}: figure {missing[0]} is not among the figures made")
    with tempfile.TemporaryDirectory() as tmp:
        page, printed = Path(tmp) / "article.html", Path(tmp) / "article.pdf"
        page.write_text(formats.page(formats.html(text, uris, links=False), title))
        cmd = [browser(out), "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
               "--allow-file-access-from-files", f"--user-data-dir={tmp}/profile",
               f"--print-to-pdf={printed}", page.as_uri()]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if p.returncode != 0 or not printed.is_file() or printed.stat().st_size == 0:
            tail = (p.stderr or p.stdout).strip().splitlines()[-1:] or ["no output"]
            raise artefacts.ArtefactError(f"{out}: chromium could not print the article ({tail[0]})")
        artefacts.save_bytes(out, fixed_dates(printed.read_bytes()))


# --- the article's figures: their links, files and data -------------------

def flat(figure: str | Path) -> str:
    """A figure's name in docs/figures/ and in the article's `figures/...`
    links: its path under results/figures/ with `/` as `_` (best/fig5.png ->
    best_fig5.png)."""
    return Path(figure).relative_to(layout.FIGURES).as_posix().replace("/", "_")


def figure_sources(figure_paths: list[str]) -> dict[str, str]:
    """The article's figure links (`figures/<flat>`) -> results/figures/ paths."""
    return {f"figures/{flat(p)}": str(p) for p in figure_paths}


def data_uri(path: str | Path) -> str:
    return "data:image/png;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")
