"""Each variant is the reference with exactly its edit, and a script Python can compile."""

from __future__ import annotations

import difflib

import pytest

from tests.controllers import variants

ALL = {**variants.MISTAKES, **variants.CORRECT}


@pytest.mark.parametrize("name", sorted(ALL))
def test_a_variant_differs_from_the_reference_by_its_edit_only(name: str) -> None:
    reference = variants.REFERENCE.read_text().split('"""', 2)[2].splitlines()
    made = variants.source(name)
    compile(made, f"{name}.py", "exec")
    diff = list(difflib.ndiff(reference, made.split('"""', 2)[2].splitlines()))
    removed = [d[2:] for d in diff if d.startswith("- ")]
    # the lines an edit changes (an edit may carry an unchanged line of context)
    expected = [o for old, new in ALL[name].edits
                for o in old.splitlines() if o not in new.splitlines()]
    assert len(removed) == len(expected)
    assert all(e.strip() in r for e, r in zip(expected, removed, strict=True))


def test_an_edit_that_does_not_match_is_an_error(monkeypatch) -> None:
    monkeypatch.setitem(variants.MISTAKES, "bogus", variants.Variant("x", (("no such", "y"),)))
    with pytest.raises(ValueError, match="occurs 0 times"):
        variants.source("bogus")
