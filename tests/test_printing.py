"""The article on paper: the Markdown's figures and quotes as HTML, the
PDF's fixed dates, and results/article.pdf of the end-to-end run read back:
it opens, holds every claim's heading, every figure and the Markdown's text."""
import html
import re
import unicodedata

import pytest

from pqrep import artefacts, formats, printing


def test_a_figure_on_its_own_line_becomes_an_image_over_its_caption():
    page = formats.html("Text before.\n\n![Figure 4. Learned *states*.](figures/fig4.png)\n\n> a quote\n> goes on\n",
                        {"figures/fig4.png": "data:image/png;base64,AAAA"})
    assert page.splitlines() == [
        "<p>Text before.</p>",
        '<figure><img src="data:image/png;base64,AAAA" alt="Figure 4. Learned *states*.">'
        "<figcaption>Figure 4. Learned <em>states</em>.</figcaption></figure>",
        "<blockquote>a quote goes on</blockquote>"]
    # a marker for `make docs` is not text; a figure no image is given for keeps its own path
    assert formats.html("a<!-- revision -->.\n<!-- cost -->\nb\n") == "<p>a. b</p>\n"
    assert 'src="figures/fig5.png"' in formats.html("![x](figures/fig5.png)\n")


def test_the_printed_page_is_a_whole_document_for_paper():
    page = formats.page("<p>x</p>\n", "A & B")
    assert page.startswith("<!DOCTYPE html>") and "<title>A &amp; B</title>" in page
    assert "@page { size: A4" in page and page.rstrip().endswith("</html>")


def test_chromium_s_two_dates_are_fixed_and_nothing_else_moves():
    raw = (b"1 0 obj\n<</Creator (x)\n/CreationDate (D:20261222075620+00'00')\n"
           b"/ModDate (D:20261222075621+00'00')>>\nendobj\n/ID (node00000100)")
    fixed = printing.fixed_dates(raw)
    assert len(fixed) == len(raw)  # the cross-reference offsets stay right
    assert fixed == raw.replace(b"20261222075620", b"20000101000000").replace(b"20261222075621", b"20000101000000")
    assert printing.fixed_dates(fixed) == fixed


def test_a_figure_the_workflow_did_not_draw_is_one_line(tmp_path):
    article = tmp_path / "article.md"
    article.write_text("# A\n\n![Figure 9.](figures/fig9.png)\n")
    with pytest.raises(artefacts.ArtefactError, match=r"article.md: figure figures/fig9.png is not among"):
        printing.pdf(article, {"figures/fig4.png": str(tmp_path / "fig4.png")}, tmp_path / "a.pdf")
    assert not (tmp_path / "a.pdf").exists()


def _words(text: str) -> str:
    """Text as the PDF's extraction and the HTML agree on it: ligatures
    split (NFKC), no whitespace."""
    return re.sub(r"\s+", "", unicodedata.normalize("NFKC", text))


def test_the_article_pdf_holds_the_article(done):
    """results/article.pdf of the end-to-end run: it opens, every heading
    (every claim's among them) and every figure of article.md is in it, and
    each block of the Markdown's text is in the PDF's text."""
    from pypdf import PdfReader
    markdown = (done / "results" / "docs" / "article.md").read_text()
    reader = PdfReader(done / "results" / "article.pdf")
    assert len(reader.pages) >= 5
    text = _words("".join(page.extract_text() for page in reader.pages))
    headings = re.findall(r"^#{1,4} (.*)$", markdown, re.M)
    assert sum(h.startswith("Claim ") for h in headings) >= 6
    for heading in headings:
        assert _words(re.sub(r"[`*]", "", heading)) in text, heading
    figures = re.findall(r"^!\[[^\]]*\]\(([^)]+)\)$", markdown, re.M)
    images = sum(len(page.images) for page in reader.pages)
    assert len(figures) >= 8 and images == len(figures)
    body = formats.html(markdown, links=False)
    blocks = re.findall(r"<(p|li|td|th|figcaption|blockquote)>(.*?)</\1>", body)
    assert len(blocks) > 100
    for _, block in blocks:
        plain = html.unescape(re.sub(r"<[^>]+>", "", block))
        assert _words(plain) in text, plain[:80]


def test_the_article_pdf_repeats_byte_for_byte(done, tmp_path):
    """Printed again from the same article and figures, the same bytes."""
    figures = sorted(str(p.relative_to(done)) for p in (done / "results" / "figures").rglob("*.png"))
    images = {link: str(done / path) for link, path in printing.figure_sources(figures).items()}
    printing.pdf(done / "results" / "docs" / "article.md", images, tmp_path / "again.pdf")
    assert (tmp_path / "again.pdf").read_bytes() == (done / "results" / "article.pdf").read_bytes()
