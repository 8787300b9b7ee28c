"""Every text colour of the HTML report against its background passes WCAG 2 AA
(4.5:1 for body text), computed from the report's own CSS."""

from __future__ import annotations

import re

import pytest

from grader.reports.html_report import _CSS

PAGE = "#ffffff"
AA = 4.5


def _rgb(colour: str) -> tuple[float, float, float]:
    h = colour.lstrip("#")
    if len(h) == 3:
        h = "".join(c * 2 for c in h)
    return tuple(int(h[i:i + 2], 16) / 255 for i in (0, 2, 4))  # type: ignore[return-value]


def luminance(colour: str) -> float:
    """WCAG 2's relative luminance."""
    def linear(c: float) -> float:
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (linear(c) for c in _rgb(colour))
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: str, b: str) -> float:
    hi, lo = sorted((luminance(a), luminance(b)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


def _rules() -> list[tuple[str, dict[str, str]]]:
    out = []
    for selector, body in re.findall(r"([^{}]+)\{([^{}]*)\}", _CSS):
        props = dict(p.split(":", 1) for p in body.split(";") if ":" in p)
        out.append((selector.strip(), {k.strip(): v.strip() for k, v in props.items()}))
    return out


def test_the_contrast_formula_gives_the_known_ratios() -> None:
    assert contrast("#000", "#fff") == pytest.approx(21.0)
    assert contrast("#b9770e", "#fff") == pytest.approx(3.68, abs=0.01)  # the old badge


def test_every_text_colour_passes_aa_on_its_background() -> None:
    body = dict(_rules())["body"]
    page_text = body["color"]
    checked = []
    for selector, props in _rules():
        colour = props.get("color")
        background = props.get("background")
        if colour is None and background is None:
            continue
        fg = colour or page_text  # a background behind the page's own text
        bg = background if background and background.startswith("#") else PAGE
        ratio = contrast(fg, bg)
        checked.append(selector)
        assert ratio >= AA, f"{selector}: {fg} on {bg} is {ratio:.2f}:1, under {AA}:1"
    # the badges, the table heads, code and captions are among them
    assert {".badge.partial", ".badge.passed", ".badge.failed", ".badge.error", "th",
            "figcaption"} <= set(checked)
