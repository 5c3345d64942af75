#!/usr/bin/env python3
"""Writes the broken vehicle models of tests/bad_inputs/models/ from models/dualhex.xml, one
edit each (README.md beside this file has the table), so that the corpus follows the real
model. malformed.xml, not_a_vehicle.xml and no_frames.xml are written by hand.

Run: .venv/bin/python tests/bad_inputs/make_bad_models.py  (from the repository root)
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def config(key, old, new):
    return (f'<config key="{key}" value="{old}"/>', f'<config key="{key}" value="{new}"/>')


ROTOR3_ACT = ('    <plugin name="rotor3" instance="dualhex" site="rotor3" gear="0 0 1 0 0 -0.014275714276855098" actdim="1" '
              'ctrllimited="true" ctrlrange="0 1"/>\n')
VARIANTS = {
    "no_rotor3": ("rotor3 site and actuator removed",
                  [('        <site name="rotor3" pos="0.06 -0.1039230484541326 0"/>\n', ""), (ROTOR3_ACT, "")]),
    "no_bottom_pitch": ("bottom frame has one hinge",
                        [('<joint name="bottom_pitch" type="hinge" axis="0 1 0"/>', "<!-- bottom_pitch removed -->")]),
    "negative_time_constant": ("config tau_esc -0.006", [config("tau_esc", "0.006", "-0.006")]),
    "top_rotor_clockwise": ("rotor2 gear +kappa", [('site="rotor2" gear="0 0 1 0 0 -0.014275714276855098"', 'site="rotor2" gear="0 0 1 0 0 0.014275714276855098"')]),
    "unknown_config_key": ("config key tau_escc, a typo",
                           [('<config key="tau_esc" value="0.006"/>', '<config key="tau_escc" value="0.006"/>')]),
    "negative_rotor_inertia": ("config rotor_inertia -4e-6", [config("rotor_inertia", "3.24e-6", "-4e-6")]),
    "unlimited_hinges": ('limited="false"', [('<joint limited="true"', '<joint limited="false"')]),
    "empty_config_value": ("config tau_esc empty, which MuJoCo would take as absent",
                           [config("tau_esc", "0.006", "")]),
    "zero_thrust_coefficient": ("config thrust_coefficient 0",
                                [config("thrust_coefficient", "5.221570012628015e-7", "0")]),
}

source = open(os.path.join(ROOT, "models", "dualhex.xml")).read()
for name, (what, edits) in VARIANTS.items():
    text = source
    for old, new in edits:
        assert text.count(old) == 1, f"{name}: edit does not match exactly once: {old!r}"
        text = text.replace(old, new)
    header = (f"<!-- Broken on purpose ({what}): written by tests/bad_inputs/make_bad_models.py from\n"
              f"     models/dualhex.xml. dualhex-sim must refuse it with exit 2, naming the field. -->\n")
    with open(os.path.join(HERE, "models", name + ".xml"), "w") as fh:
        fh.write(header + text)
    print("wrote", name)
