"""Units and labels for people: the plotting scripts' one place for them.

The files carry UDUNITS-2 strings ("N*m", "rad/s^2", "kg*m^2", "s-1", "1"); a figure shows
them as a reader of a paper expects ("N·m", "rad/s²", "kg·m²", "s⁻¹", nothing):

    >>> unit_text("N*m*s/rad")
    'N·m·s/rad'
    >>> unit_text("rad/s^2"), unit_text("s-1"), unit_text("1")
    ('rad/s²', 's⁻¹', '')
    >>> axis_label("tracking error", "rad")
    'tracking error (rad)'
    >>> axis_label("estimate / true value", "1")
    'estimate / true value (dimensionless)'

A dimensionless quantity ("1", "", None) has no unit to show: axis_label says "(dimensionless)"
(dimensionless="omit": nothing). unit_text leaves text it does not know as it is.
"""
import re

_SUPERSCRIPT = str.maketrans("0123456789-.", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻·")
_FRACTIONS = {"0.5": "¹ᐟ²", "-0.5": "⁻¹ᐟ²", "1.5": "³ᐟ²"}
_NAMES = {"us": "µs", "degree": "°", "degrees": "°", "ohm": "Ω"}


def _power(p):
    p = p.strip("()")
    if p in _FRACTIONS:
        return _FRACTIONS[p]
    if re.fullmatch(r"-?\d+", p):
        return "" if p == "1" else p.translate(_SUPERSCRIPT)
    return "^" + p  # e.g. a symbolic power: left as written


def dimensionless(units):
    """True for a pure number's unit string ("1", "", None, "dimensionless")."""
    return units is None or str(units).strip() in ("", "1", "dimensionless")


def unit_text(units):
    """A UDUNITS-2 unit string as display text: products with "·", powers as superscripts
    ("^2", "**2" or a bare "2" after a symbol), "us" as "µs"; "" for a pure number."""
    if dimensionless(units):
        return ""
    s = str(units).strip()
    s = s.replace("**", "^")
    # Powers: "^2", "^-1", "^(0.5)", "^0.5", and UDUNITS' bare exponents ("s-1", "m2").
    s = re.sub(r"\^\(?(-?\d+(?:\.\d+)?)\)?", lambda m: _power(m.group(1)), s)
    s = re.sub(r"(?<=[A-Za-zµΩ)])(-?\d+)(?![\d.])", lambda m: _power(m.group(1)), s)
    # Products: "*", "." between symbols, and a space between symbols ("N m").
    s = re.sub(r"\s*\*\s*", "·", s)
    s = re.sub(r"(?<=[A-Za-zµ⁰¹²³⁴⁵⁶⁷⁸⁹½)])\s+(?=[A-Za-zµ(])", "·", s)
    return "".join(_NAMES.get(tok, tok) for tok in re.split(r"([A-Za-z]+)", s))


def axis_label(what, units, dimensionless="say"):
    """"what (unit)" in display text; a pure number: "what (dimensionless)", or "what" alone with
    dimensionless="omit"."""
    u = unit_text(units)
    if u:
        return "%s (%s)" % (what, u)
    return what if dimensionless == "omit" else "%s (dimensionless)" % what


def add_dpi_option(parser, default=110):
    """--dpi on a plotting script's argument parser (the PNG's dots per inch)."""
    parser.add_argument("--dpi", type=float, default=default,
                        help="the PNG's resolution in dots per inch (default %g)" % default)


_COLUMN = re.compile(r"^(.*\S)\s*\[([^\]]*)\]$")


def column_label(column):
    """A file's column label "x4+Be1 [N*m*s/rad]" as display text "x4+Be1 (N·m·s/rad)"."""
    m = _COLUMN.match(str(column))
    return axis_label(m.group(1), m.group(2), dimensionless="omit") if m else str(column)


def legend_outside(ax, **kw):
    """The legend right of the axes, off the data (savefig with bbox_inches="tight", or
    tight_layout, keeps it in the figure)."""
    kw.setdefault("fontsize", "small")
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False, **kw)
