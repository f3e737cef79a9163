"""Every cross-check of a model file (issues 3 and 4): a minimal bad file, the
exact located message (FILE:LINE:COLUMN: PATH: message) and exit code 2 from
`rotordtf validate`, never a traceback."""

from __future__ import annotations


import pytest
from typer.testing import CliRunner

from rotordtf.cli import app

runner = CliRunner()

from conftest import BASE_MODEL_YAML as BASE  # noqa: E402
TWO = BASE.replace("disks:", """  - name: o
    nodes:
      - {id: p, z: 0.2}
      - {id: q, z: 0.5}
    segments:
      - {id: t1, from: p, to: q, material: steel, d_outer: 0.1, d_inner: 0.08}
disks:""") + "intershaft_bearings:\n  - {id: X1, inner: b, outer: q}\n"
S2 = "{id: s2, from: b, to: c, material: steel, d_outer: 0.05}"


def s2(fields):
    """Segment s2 with other fields."""
    return S2.replace("material: steel, d_outer: 0.05", fields)


THICK = BASE.replace("      - " + S2 + "\n", "").replace("{id: d1, node: b, m: 10,", "{id: d1, node: b, to: c, m: 10,")

# name: (base, old, new, marker of the reported line, expected 'LINE:COL: PATH: message')
CASES = {
    "unknown node of a disk": (BASE, "node: b, m:", "node: q, m:", "id: d1",
        "14:20: disks[0].node: unknown node 'q' for disk 'd1' (known: a, b, c)"),
    "unknown node of a bearing": (BASE, "{id: B2, node: c,", "{id: B2, node: cc,", "id: B2",
        "17:20: bearings[1].node: unknown node 'cc' for bearing 'B2'; did you mean 'c'? (known: a, b, c)"),
    "unknown node of a support": (BASE, "bearings:", "supports:\n  - {node: zz}\nbearings:", "node: zz",
        "16:12: supports[0].node: unknown node 'zz' for support (known: a, b, c)"),
    "unknown node of a segment": (BASE, "to: c,", "to: cc,", "id: s2",
        "12:31: rotors[0].segments[1].to: unknown node 'cc' for 'to' of segment 's2'; did you mean 'c'? (known: a, b, c)"),
    "segment joining two rotors": (TWO, "{id: t1, from: p,", "{id: t1, from: a,", "id: t1",
        "18:24: rotors[1].segments[0].from: node 'a' is on rotor 'r'; expected a node of rotor 'o', which segment 't1' belongs to"),
    "segment joining nodes at the same z": (BASE, "{id: c, z: 1.0}", "{id: c, z: 0.5}", "id: s2",
        "12:9: rotors[0].segments[1]: segment 's2' has length 0 m (from 'b' at z = 0.5 m to 'c' at z = 0.5 m); expected a length > 0: 'to' must lie after 'from' along z"),
    "negative segment length": (BASE, "from: b, to: c,", "from: c, to: b,", "id: s2",
        "12:9: rotors[0].segments[1]: segment 's2' has length -0.5 m (from 'c' at z = 1 m to 'b' at z = 0.5 m); expected a length > 0: 'to' must lie after 'from' along z"),
    "overlapping segments": (BASE, "{id: s2, from: b, to: c,", "{id: s2, from: a, to: c,", "id: s2",
        "12:9: rotors[0].segments[1]: segment 's2' (z 0..1 m) overlaps segment 's1' (z 0..0.5 m) on rotor 'r'; expected segments end to end"),
    "node no segment reaches": (BASE, "{id: c, z: 1.0}", "{id: c, z: 1.0}\n      - {id: e, z: 2.0}", "id: e",
        "10:9: rotors[0].nodes[3]: node 'e' is not the end of any segment of rotor 'r'; expected every node joined by a segment (or a thick disk)"),
    "zero diameter": (BASE, S2, s2("material: steel, d_outer: 0"), "id: s2",
        '12:60: rotors[0].segments[1].d_outer: expected a length > 0 m; found 0'),
    "negative diameter": (BASE, S2, s2("material: steel, d_outer: -5 mm"), "id: s2",
        "12:60: rotors[0].segments[1].d_outer: expected a length > 0 m; found '-5 mm' (= -0.005 m)"),
    "zero area": (BASE, S2, s2("material: steel, A: 0, I: 1e-8"), "id: s2",
        '12:54: rotors[0].segments[1].A: expected an area > 0 m^2; found 0'),
    "negative mass": (BASE, "m: 10,", "m: -1,", "id: d1",
        '14:26: disks[0].m: expected a mass >= 0 kg; found -1'),
    "negative inertia": (BASE, "Ip: 0.2}", "Ip: -0.2 kg*m^2}", "id: d1",
        "14:43: disks[0].Ip: expected a mass moment of inertia >= 0 kg*m^2; found '-0.2 kg*m^2' (= -0.2 kg*m^2)"),
    "inner equals outer": (BASE, S2, s2("material: steel, d_outer: 0.05, d_inner: 50 mm"), "id: s2",
        '12:75: rotors[0].segments[1].d_inner: expected d_inner < d_outer = 0.05 m; found 0.05 m'),
    "inner larger than outer": (BASE, S2, s2("material: steel, d_outer: 0.05, d_inner: 0.06"), "id: s2",
        '12:75: rotors[0].segments[1].d_inner: expected d_inner < d_outer = 0.05 m; found 0.06 m'),
    "intershaft bearing on one rotor": (BASE, "bearings:", "intershaft_bearings:\n  - {id: X, inner: a, outer: c}\nbearings:", "id: X",
        "16:5: intershaft_bearings[0]: intershaft bearing 'X' joins nodes 'a' and 'c', both on rotor 'r'; expected nodes on two different rotors"),
    "duplicate node id": (BASE, "{id: c, z: 1.0}", "{id: a, z: 1.0}", "id: a, z: 1.0",
        "9:14: rotors[0].nodes[2].id: duplicate node id 'a'; expected node ids unique across the whole model (first at rotors[0].nodes[0].id, line 7)"),
    "duplicate node id across rotors": (TWO, "{id: p, z: 0.2}", "{id: a, z: 0.2}", "id: a, z: 0.2",
        "15:14: rotors[1].nodes[0].id: duplicate node id 'a'; expected node ids unique across the whole model (first at rotors[0].nodes[0].id, line 7)"),
    "duplicate segment id": (BASE, "{id: s2,", "{id: s1,", "id: s1, from: b",
        "12:14: rotors[0].segments[1].id: duplicate segment id 's1'; expected it unique in the model (first at rotors[0].segments[0].id, line 11)"),
    "duplicate disk id": (BASE, "bearings:", "  - {id: d1, node: c, m: 1, Id: 0, Ip: 0}\nbearings:", "id: d1, node: c",
        "15:10: disks[1].id: duplicate disk id 'd1'; expected it unique in the model (first at disks[0].id, line 14)"),
    "duplicate bearing id": (BASE, "{id: B2,", "{id: B1,", "id: B1, node: c",
        "17:10: bearings[1].id: duplicate bearing id 'B1'; expected it unique in the model (first at bearings[0].id, line 16)"),
    "bearing and intershaft bearing ids": (TWO, "{id: X1,", "{id: B1,", "id: B1, inner",
        "25:10: intershaft_bearings[0].id: duplicate bearing id 'B1'; expected it unique in the model (first at bearings[0].id, line 22)"),
    "duplicate rotor name": (TWO, "  - name: o\n", "  - name: r\n", "name: r\n    nodes:\n      - {id: p",
        "13:11: rotors[1].name: duplicate rotor name 'r'; expected it unique in the model (first at rotors[0].name, line 5)"),
    "rotor without support": (BASE, "bearings:\n  - {id: B1, node: a, kxx: 1e7, kyy: 1e7}\n  - {id: B2, node: c, kxx: 1e7, kyy: 1e7}\n", "", "name: r",
        "5:5: rotors[0]: rotor 'r' has no support (no bearing, pinned support or intershaft bearing on its nodes); expected one, or 'free: true' for a free-free rotor"),
    "NaN position": (BASE, "{id: b, z: 0.5}", "{id: b, z: .nan}", "id: b, z",
        '8:20: rotors[0].nodes[1].z: expected a finite length; found nan'),
    "infinite modulus": (BASE, "E: 200 GPa", "E: .inf", "steel:",
        '3:14: materials.steel.E: expected a finite modulus (pressure); found inf'),
    "infinite mass string": (BASE, "m: 10,", "m: inf kg,", "id: d1",
        "14:26: disks[0].m: expected a finite mass; found 'inf kg' (= inf kg)"),
    "speed with a length unit": (BASE, "disks:", "operating: {min: 0, max: 3 m}\ndisks:", "operating:",
        "13:26: operating.max: expected an angular speed (a number in rad/s, or a string with a unit such as '10000 rpm'); found '3 m', which is a length"),
    "speed with a frequency-free unit": (BASE, "disks:", "operating: {min: 10 kg, max: 3000 rpm}\ndisks:", "operating:",
        "13:18: operating.min: expected an angular speed (a number in rad/s, or a string with a unit such as '10000 rpm'); found '10 kg', which is a mass"),
    "ratio 0": (BASE, "  - name: r\n", "  - name: r\n    ratio: 0\n", "ratio",
        '6:12: rotors[0].ratio: expected a non-zero number; found 0'),
    "stiffness with a damping unit": (BASE, "{id: B1, node: a, kxx: 1e7,", "{id: B1, node: a, kxx: 1 lbf*s/in,", "id: B1",
        "16:28: bearings[0].kxx: expected a stiffness (a number in N/m, or a string with a unit such as '1.5e5 lbf/in'); found '1 lbf*s/in', which is a damping coefficient"),
  # issue 4
    "steps not adding up": (BASE, S2, s2("material: steel, steps: [{length: 0.2, d_outer: 0.05}, {length: 0.2, d_outer: 0.04}]"), "id: s2",
        "12:51: rotors[0].segments[1].steps: the steps of segment 's2' add up to 0.4 m; expected the segment length 0.5 m (z 0.5..1 m)"),
    "step of zero length": (BASE, S2, s2("material: steel, steps: [{length: 0, d_outer: 0.05}, {length: 0.5, d_outer: 0.04}]"), "id: s2",
        '12:68: rotors[0].segments[1].steps[0].length: expected a length > 0 m; found 0'),
    "step without section": (BASE, S2, s2("material: steel, steps: [{length: 0.1, d_outer: 0.05}, {length: 0.4}]"), "id: s2",
        '12:89: rotors[0].segments[1].steps[1].d_outer: no section given for this step; expected d_outer (and optionally d_inner), or both A and I'),
    "step bore too large": (BASE, S2, s2("material: steel, steps: [{length: 0.1, d_outer: 0.05, d_inner: 0.05}, {length: 0.4, d_outer: 0.04}]"), "id: s2",
        '12:97: rotors[0].segments[1].steps[0].d_inner: expected d_inner < d_outer = 0.05 m; found 0.05 m'),
    "steps and a section": (BASE, S2, s2("material: steel, d_outer: 0.05, steps: [{length: 0.5, d_outer: 0.05}]"), "id: s2",
        '12:60: rotors[0].segments[1].d_outer: steps and d_outer given together; expected the section in each step only'),
    "taper to zero": (BASE, S2, s2("material: steel, d_outer: 0.05, d_outer_end: 0"), "id: s2",
        '12:79: rotors[0].segments[1].d_outer_end: expected a length > 0 m; found 0'),
    "taper bore reaching outer": (BASE, S2, s2("material: steel, d_outer: 0.05, d_inner: 0.02, d_outer_end: 0.03, d_inner_end: 0.03"), "id: s2",
        '12:113: rotors[0].segments[1].d_inner_end: expected d_inner_end < d_outer_end = 0.03 m; found 0.03 m'),
    "taper bore reaching outer at the end": (BASE, S2, s2("material: steel, d_outer: 0.05, d_inner: 0.03, d_outer_end: 0.03"), "id: s2",
        '12:94: rotors[0].segments[1].d_outer_end: expected d_outer_end > d_inner = 0.03 m (the bore at the end node is d_inner unless d_inner_end is given); found 0.03 m'),
    "taper with A and I": (BASE, S2, s2("material: steel, A: 1e-3, I: 1e-8, d_outer_end: 0.03"), "id: s2",
        '12:54: rotors[0].segments[1].A: a taper given with A/I; expected diameters (d_outer, d_inner at the start node, d_outer_end, d_inner_end at the end node)'),
    "both taper styles": (BASE, S2, s2("material: steel, d_outer_end: 0.03, profile: [{z: 0.5, d_outer: 0.05}, {z: 1.0, d_outer: 0.03}]"), "id: s2",
        '12:64: rotors[0].segments[1].d_outer_end: profile and d_outer_end given together; expected one taper style: a profile, or d_outer_end/d_inner_end'),
    "profile not covering the end": (BASE, S2, s2("material: steel, profile: [{z: 0.5, d_outer: 0.05}, {z: 0.9, d_outer: 0.03}]"), "id: s2",
        "12:90: rotors[0].segments[1].profile[1].z: profile of segment 's2' ends at z = 0.9 m; expected it to cover the segment exactly, from z = 0.5 to 1 m"),
    "profile not covering the start": (BASE, S2, s2("material: steel, profile: [{z: 0.4, d_outer: 0.05}, {z: 1.0, d_outer: 0.03}]"), "id: s2",
        "12:65: rotors[0].segments[1].profile[0].z: profile of segment 's2' starts at z = 0.4 m; expected it to cover the segment exactly, from z = 0.5 to 1 m"),
    "profile not increasing": (BASE, S2, s2("material: steel, profile: [{z: 0.5, d_outer: 0.05}, {z: 0.8, d_outer: 0.04}, {z: 0.7, d_outer: 0.04}, {z: 1.0, d_outer: 0.03}]"), "id: s2",
        '12:115: rotors[0].segments[1].profile[2].z: profile z = 0.7 m after z = 0.8 m; expected increasing z'),
    "profile diameter zero": (BASE, S2, s2("material: steel, profile: [{z: 0.5, d_outer: 0.05}, {z: 1.0, d_outer: 0}]"), "id: s2",
        '12:104: rotors[0].segments[1].profile[1].d_outer: expected a length > 0 m; found 0'),
    "profile bore too large": (BASE, S2, s2("material: steel, profile: [{z: 0.5, d_outer: 0.05}, {z: 1.0, d_outer: 0.03, d_inner: 0.04}]"), "id: s2",
        '12:119: rotors[0].segments[1].profile[1].d_inner: expected d_inner < d_outer = 0.03 m; found 0.04 m'),
    "integration on a uniform segment": (BASE, S2, s2("material: steel, d_outer: 0.05, integration: {steps: 10}"), "id: s2",
        '12:66: rotors[0].segments[1].integration: integration given for a segment that is not tapered; expected it only with d_outer_end/d_inner_end or a profile'),
    "integration steps 0": (BASE, S2, s2("material: steel, d_outer: 0.05, d_outer_end: 0.04, integration: {steps: 0}"), "id: s2",
        '12:106: rotors[0].segments[1].integration.steps: expected a number >= 1; found 0'),
    "integration method unknown": (BASE, S2, s2("material: steel, d_outer: 0.05, d_outer_end: 0.04, integration: {method: rk4}"), "id: s2",
        "12:107: rotors[0].segments[1].integration.method: expected 'magnus' or 'midpoint'; found 'rk4'"),
    "integration tolerance 0": (BASE, S2, s2("material: steel, d_outer: 0.05, d_outer_end: 0.04, integration: {tol: 0}"), "id: s2",
        '12:104: rotors[0].segments[1].integration.tol: expected a number > 0; found 0'),
    "rigid segment with a section": (BASE, S2, s2("rigid: true, d_outer: 0.05"), "id: s2",
        '12:56: rotors[0].segments[1].d_outer: d_outer given for a rigid segment; expected no section (a rigid segment takes only m, Id, Ip)'),
    "rigid segment negative mass": (BASE, S2, s2("rigid: true, m: -2"), "id: s2",
        '12:50: rotors[0].segments[1].m: expected a mass >= 0 kg; found -2'),
    "mass on a flexible segment": (BASE, S2, s2("material: steel, d_outer: 0.05, m: 2"), "id: s2",
        "12:69: rotors[0].segments[1].m: m given for a segment that is not rigid; expected 'rigid: true' with m, Id, Ip (or a disk)"),
    "flexible segment without material": (BASE, S2, s2("d_outer: 0.05"), "id: s2",
        '12:9: rotors[0].segments[1].material: missing: this field is required (only a rigid segment has no material)'),
    "thick disk and a segment between its faces": (BASE, "{id: d1, node: b,", "{id: d1, node: b, to: c,", "id: d1",
        "14:27: disks[0].to: segment 's2' and thick disk 'd1' both join nodes 'b' and 'c'; expected no shaft segment between the faces of a thick disk (the disk replaces it)"),
    "thick disk faces not adjacent": (BASE, "{id: d1, node: b,", "{id: d1, node: a, to: c,", "id: d1",
        "14:27: disks[0].to: thick disk 'd1' between 'a' and 'c': node(s) b of rotor 'r' lie between its faces; expected two adjacent nodes"),
    "thick disk faces on two rotors": (TWO, "{id: d1, node: b,", "{id: d1, node: p, to: c,", "id: d1",
        "20:27: disks[0].to: thick disk 'd1' between 'p' and 'c': 'c' is on rotor 'r', 'p' on rotor 'o'; expected two adjacent nodes of one rotor"),
    "thick disk faces reversed": (THICK, "node: b, to: c,", "node: c, to: b,", "id: d1",
        "13:27: disks[0].to: thick disk 'd1' between 'c' and 'b' has thickness -0.5 m (z = 1 to 0.5 m); expected 'to' after 'node' along z"),
    "thick disk geometry and mass": (THICK, "m: 10, Id: 0.1, Ip: 0.2}", "m: 10, Id: 0.1, Ip: 0.2, material: steel, d_outer: 0.3}", "id: d1",
        '13:65: disks[0].material: material given with m; expected the mass data either as m, Id, Ip or as geometry (material, d_outer, d_inner), not both'),
    "thin disk by geometry": (BASE, "m: 10, Id: 0.1, Ip: 0.2}", "material: steel, d_outer: 0.3}", "id: d1",
        "14:33: disks[0].material: material given for a thin disk; expected 'to' (the second face, which sets the thickness) with a disk given by geometry"),
    "thick disk geometry bore too large": (THICK, "m: 10, Id: 0.1, Ip: 0.2}", "material: steel, d_outer: 0.3, d_inner: 0.3}", "id: d1",
        '13:70: disks[0].d_inner: expected d_inner < d_outer = 0.3 m; found 0.3 m'),
    "thick disk unknown material": (THICK, "m: 10, Id: 0.1, Ip: 0.2}", "material: stell, d_outer: 0.3}", "id: d1",
        "13:40: disks[0].material: unknown material 'stell'; did you mean 'steel'? (known: steel)"),
    "disk without mass": (BASE, "m: 10, Id: 0.1, Ip: 0.2}", "Id: 0.1, Ip: 0.2}", "id: d1",
        '14:5: disks[0].m: missing: m is required'),
}


def _line(text: str, marker: str) -> int:
    return text[:text.index(marker)].count("\n") + 1


def validate(*args):
    return runner.invoke(app, ["validate", *map(str, args)])


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_check_is_located_and_exits_2(case, tmp_path):
    base, old, new, marker, expected = CASES[case]
    assert old in base, case
    text = base.replace(old, new, 1)
    path = tmp_path / "m.yaml"
    path.write_text(text, encoding="utf-8")
    res = validate(path)
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output
    assert f"{path}:{expected}" in res.output.splitlines(), res.output
    assert int(expected.split(":")[0]) == _line(text, marker)


def test_the_base_models_are_valid(tmp_path):
    for name, text in (("base", BASE), ("two", TWO), ("thick", THICK)):
        path = tmp_path / f"{name}.yaml"
        path.write_text(text, encoding="utf-8")
        res = validate(path)
        assert res.exit_code == 0, res.output
        assert "warning" not in res.output


def test_intershaft_bearing_at_different_z_warns(tmp_path):
    path = tmp_path / "m.yaml"
    text = TWO.replace("inner: b, outer: q", "inner: a, outer: q")
    path.write_text(text, encoding="utf-8")
    res = validate(path)
    assert res.exit_code == 0, res.output
    line = _line(text, "id: X1")
    assert (f"{path}:{line}:5: intershaft_bearings[0]: warning: intershaft bearing 'X1' joins "
            "nodes at different axial positions (inner z = 0 m, outer z = 0.5 m)") in res.output


def test_an_intershaft_bearing_counts_as_a_support(tmp_path):
    # rotor o has no bearing of its own: the intershaft bearing X1 holds it
    path = tmp_path / "m.yaml"
    path.write_text(TWO, encoding="utf-8")
    assert validate(path).exit_code == 0
    path.write_text(TWO.split("intershaft_bearings:")[0], encoding="utf-8")
    res = validate(path)
    assert res.exit_code == 2 and "rotors[1]: rotor 'o' has no support" in res.output


def test_a_free_rotor_needs_no_support(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(BASE.split("bearings:")[0].replace("  - name: r\n", "  - name: r\n    free: true\n"))
    assert validate(path).exit_code == 0


def test_thick_disk_and_rigid_segment_close_the_gap(tmp_path):
    # node c is reached only through the thick disk; a rigid link needs no material
    rigid = BASE.replace(S2, "{id: s2, from: b, to: c, rigid: true, m: 2, Id: 0.01, Ip: 0.02}")
    for text in (THICK, rigid):
        path = tmp_path / "m.yaml"
        path.write_text(text, encoding="utf-8")
        res = validate(path)
        assert res.exit_code == 0, res.output


def test_several_problems_are_all_reported(tmp_path):
    text = (BASE.replace("m: 10,", "m: -1,").replace("to: c,", "to: cc,")
            .replace("{id: B2,", "{id: B1,"))
    path = tmp_path / "m.yaml"
    path.write_text(text, encoding="utf-8")
    res = validate(path)
    lines = [x for x in res.output.splitlines() if x.startswith(f"{path}:")]
    assert res.exit_code == 2 and len(lines) == 3, res.output
    assert [int(x[len(str(path)) + 1:].split(":")[0]) for x in lines] == [12, 14, 17]


def test_null_material_of_a_shaft_segment_is_an_error(tmp_path):
    from rotordtf.model import ModelError, loads_model

    text = """name: x
materials: {st: {E: 2e11, rho: 7800}}
rotors:
  - name: r
    nodes: [{id: a, z: 0}, {id: b, z: 0.5}]
    segments: [{id: s, from: a, to: b, material: null, d_outer: 0.04}]
supports: [{node: a}, {node: b}]
"""
    with pytest.raises(ModelError) as err:
        loads_model(text, source="m.yaml")
    assert "m.yaml:6:" in str(err.value) and "rotors[0].segments[0].material" in str(err.value)
    assert "found null" in str(err.value)


def test_a_diameter_in_mm_given_as_a_bare_number_warns(tmp_path):
    path = tmp_path / "m.yaml"
    text = BASE.replace("d_outer: 0.05}\n      - {id: s2", "d_outer: 60}\n      - {id: s2")
    assert text != BASE
    path.write_text(text, encoding="utf-8")
    res = validate(path)
    assert res.exit_code == 0, res.output
    assert "rotors[0].segments[0].d_outer: warning: d_outer = 60 m is larger than any machine shaft" in res.output
    assert "did you mean '60 mm'?" in res.output
    path.write_text(BASE, encoding="utf-8")
    assert "warning" not in validate(path).output
