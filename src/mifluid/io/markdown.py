"""How numbers appear in the tables people read (the Markdown beside each CSV): one place."""


def significant(value, digits=3):
    """A number as people read it: ``digits`` significant figures, "–" where there is none
    (None or NaN)."""
    if value is None or value != value:
        return "–"
    return f"{value:.{digits}g}"


def plus_minus(value, error):
    """``value ± error`` in 3 and 2 significant figures; the value alone where the error is
    NaN (one seed), "–" where the value is."""
    if value is None or value != value:
        return "–"
    return significant(value) + (f" ± {significant(error, 2)}" if error == error else "")
