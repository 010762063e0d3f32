"""The trajectory read with h5py (Debian's), checked the way the H5MD 1.1
text and its units module state things: no shakebox code reads the file
here. Also what H5MD leaves to the writer and shakebox promises: species
names, column names of multi-column observables, a description of every
dataset."""
import pwd
import os

import h5py
import numpy as np
import pytest

from conftest import SMALL_TOML, cli

UNITS = {"cm", "g", "s", "dyn", "erg", "rad", "Hz"}  # the symbols shakebox uses


@pytest.fixture(scope="module")
def f(work_dir):
    config = work_dir / "spec.toml"
    config.write_text(SMALL_TOML + "contacts = true\n")
    path = work_dir / "spec.h5"
    cli("run", config, "-o", path, "-q")
    with h5py.File(path, "r") as handle:
        yield handle


def vl_ascii(attribute_id):
    """True when the attribute is a variable-length string in ASCII."""
    t = attribute_id.get_type()
    return (isinstance(t, h5py.h5t.TypeStringID) and t.is_variable_str()
            and t.get_cset() == h5py.h5t.CSET_ASCII)


def attribute_id(obj, name):
    return h5py.h5a.open(obj.id, name.encode())


def datasets(group):
    found = []
    group.visititems(lambda name, o: found.append(o) if isinstance(o, h5py.Dataset) else None)
    return found


def test_h5md_group_version_author_creator(f):
    h5md = f["h5md"]
    assert list(h5md.attrs["version"]) == [1, 1]
    # The login name of whoever ran it (H5MD: "the person responsible").
    assert f["h5md/author"].attrs["name"] == pwd.getpwuid(os.geteuid()).pw_name
    assert f["h5md/creator"].attrs["name"] == "shakebox"
    version = f["h5md/creator"].attrs["version"]
    assert isinstance(version, str) and len(version) > 0 and "(" in version  # version (commit)
    for obj, name in [(f["h5md/author"], "name"), (f["h5md/creator"], "name"),
                      (f["h5md/creator"], "version")]:
        assert vl_ascii(attribute_id(obj, name)), name


def test_units_module_is_declared(f):
    units = f["h5md/modules/units"]
    assert list(units.attrs["version"]) == [1, 0]
    assert units.attrs["system"] == "SI"
    a = attribute_id(units, "system")
    assert a.get_space().get_simple_extent_type() == h5py.h5s.SCALAR
    assert a.get_type().is_variable_str()


def test_every_unit_is_a_scalar_vl_ascii_string_of_the_si_system(f):
    seen = 0
    for d in datasets(f):
        if "unit" not in d.attrs:
            continue
        seen += 1
        a = attribute_id(d, "unit")
        assert a.get_space().get_simple_extent_type() == h5py.h5s.SCALAR, d.name
        assert vl_ascii(a), d.name
        unit = d.attrs["unit"]
        assert isinstance(unit, str), (d.name, unit)  # not b'cm'
        # Unit factors separated by spaces: at most one number, first; each
        # symbol once, optionally raised to a signed non-zero power.
        symbols = []
        for k, factor in enumerate(unit.split(" ")):
            if factor.replace(".", "", 1).isdigit():
                assert k == 0, (d.name, unit)
                continue
            symbol = factor.rstrip("+-0123456789")
            power = factor[len(symbol):]
            assert symbol in UNITS, (d.name, unit)
            assert power == "" or (power[0] in "+-" and int(power) != 0), (d.name, unit)
            symbols.append(symbol)
        assert len(symbols) == len(set(symbols)), (d.name, unit)
    assert seen >= 20
    assert f["particles/all/velocity/value"].attrs["unit"] == "cm s-1"
    assert f["particles/all/velocity/time"].attrs["unit"] == "s"
    assert f["observables/energy_audit/value"].attrs["unit"] == "erg"


def test_particles_group_and_box(f):
    box = f["particles/all/box"]
    assert box.attrs["dimension"] == 2
    assert [str(b) for b in box.attrs["boundary"]] == ["none", "none"]
    assert box["edges"].shape == (2,)
    n = f["particles/all/radius"].shape[0]
    for name in ["position", "velocity", "angle", "omega", "force"]:
        g = f["particles/all"][name]
        steps = g["step"][:]
        assert g["time"].shape == steps.shape and g["value"].shape[:2] == (len(steps), n)
        assert np.all(np.diff(steps) > 0)


def test_species_is_an_enumeration_naming_the_species(f):
    species = f["particles/all/species"]
    names = h5py.check_enum_dtype(species.dtype)
    assert names == {"grain": 0, "intruder": 1, "wall": 2}
    values = species[:]
    assert (values == 1).sum() == 1  # one intruder
    assert (values == 0).sum() == 60 and (values == 2).sum() > 0


def test_multi_column_observables_name_their_columns(f):
    expected = {
        "observables/kinetic_energy": ["translational", "rotational"],
        "observables/potential_energy": ["gravitational", "elastic"],
        "observables/energy_audit": ["wall_work", "dissipated_normal", "dissipated_shear",
                                     "balance_error"],
        "observables/intruder_position": ["x", "y"],
        "observables/intruder_velocity": ["x", "y"],
    }
    for group, columns in expected.items():
        value = f[group]["value"]
        assert [str(c) for c in value.attrs["columns"]] == columns, group
        assert value.shape[1] == len(columns), group
        assert value.attrs["columns"].dtype.kind == "O", group  # variable length: str
    for name, d in f["observables"].items():
        value = d["value"]
        if value.ndim > 1:
            assert "columns" in value.attrs, name


def test_every_dataset_describes_itself(f):
    for d in datasets(f):
        text = d.attrs.get("description")
        assert isinstance(text, str) and len(text) > 5, d.name
    assert f["observables/energy_audit/value"].attrs["description"].startswith("energy audit")


def test_contacts_name_their_columns(f):
    c = f["connectivity/contacts"]
    assert [str(x) for x in c["pair"].attrs["columns"]] == ["first", "second"]
    counts = c["count/value"][:]
    assert c["pair"].shape == (counts.sum(), 2)


def test_author_from_the_config(work_dir, small_toml):
    path = work_dir / "authored.h5"
    cli("run", small_toml, "-o", path, "-q", "--set", "output.author=Ada Lovelace",
        "--set", "run.duration_s=0.2")
    with h5py.File(path, "r") as f:
        assert f["h5md/author"].attrs["name"] == "Ada Lovelace"
    bad = cli("run", small_toml, "-o", work_dir / "never.h5", "-q", "--set",
              "output.author=" + "x" * 201, check=False)
    assert bad.returncode == 2 and "output.author" in bad.stderr
    assert not (work_dir / "never.h5").exists()
