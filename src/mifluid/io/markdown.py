"""How numbers appear in the tables people read (the Markdown beside each CSV): one place."""


def significant(value, digits=3):
    """A number as people read it: ``digits`` significant figures, "–" where there is none
    (None or NaN)."""
    if value is None or value != value:
        return "–"
    return f"{value:.{digits}g}"
