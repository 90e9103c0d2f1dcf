"""Bad input raises CaseError with the key path and the CLI's message."""

import pytest

import gallop
from conftest import THREE_SPAN, cli


def _tables():
    import tomllib

    return tomllib.loads(THREE_SPAN.read_text())


def test_invalid_value_names_the_key_like_the_cli(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(THREE_SPAN.read_text().replace("ea = 1.0e8", "ea = -1.0e8"))
    with pytest.raises(gallop.CaseError) as e:
        gallop.Case.from_toml(bad)
    assert e.value.key == "conductor.ea"
    assert e.value.path == str(bad)
    p = cli("static", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"gallop: error: {e.value}"


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda t: t["conductor"].update(ea="stiff"), "conductor.ea"),
        (lambda t: t["conductor"].update(colour=3.0), "conductor.colour"),
        (lambda t: t["support"][1].update(x=-5.0), None),
        (lambda t: t["wind"].update(speed=-1.0), "wind.speed"),
        (lambda t: t.pop("conductor"), None),
    ],
    ids=["wrong-type", "unknown-key", "supports-out-of-order", "negative-wind", "missing-table"],
)
def test_from_dict_errors_carry_the_key(edit, key):
    tables = _tables()
    edit(tables)
    with pytest.raises(gallop.CaseError) as e:
        gallop.Case.from_dict(tables, label=str(THREE_SPAN))
    assert e.value.message == str(e.value)
    if key is not None:
        assert e.value.key == key
    assert e.value.key is None or e.value.key in str(e.value)


def test_with_refuses_impossible_values():
    case = gallop.Case.from_toml(THREE_SPAN)
    with pytest.raises(gallop.CaseError) as e:
        case.with_(wind_speed=-3.0)
    assert e.value.key == "wind.speed"
    with pytest.raises(TypeError):
        case.with_(wind=3.0)


def test_missing_file_is_a_case_error_without_key(tmp_path):
    with pytest.raises(gallop.CaseError) as e:
        gallop.Case.from_toml(tmp_path / "none.toml")
    assert e.value.key is None


def test_bad_stability_arguments():
    case = gallop.Case.from_toml(THREE_SPAN)
    with pytest.raises(ValueError, match="negative"):
        case.stability([-1.0, 2.0])
    with pytest.raises(ValueError, match="basis"):
        case.stability([1.0, 2.0], modes=10, basis=5)
