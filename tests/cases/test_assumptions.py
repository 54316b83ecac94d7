"""The assumption records (cases/data/paper/assumptions.toml): they load, match ASSUMPTIONS.md, hold the values the
paper cases use, apply cleanly, and bad records are refused naming the file, the key and the problem."""

from __future__ import annotations

import shutil

import pytest

from cases import CaseError, load_case, paper_case_paths
from cases.assumptions import (
    MARKDOWN_FILE,
    RECORDS_FILE,
    alternatives,
    applicability,
    apply,
    changed_subcases,
    load_assumptions,
    markdown_ids,
    model_value,
)
from cases.schema import Distribution


@pytest.fixture(scope="module")
def records():
    return load_assumptions()


@pytest.fixture(scope="module")
def paper():
    return [load_case(p) for p in paper_case_paths()]


def test_records_and_assumptions_md_list_the_same_ids(records):
    assert sorted(r.id for r in records) == sorted(markdown_ids())
    assert len(records) == 18  # the 17 readings of the brief and A-OMEGA (rotor speed relative to the shaft)


def test_every_record_has_an_alternative_or_says_why_not(records):
    for record in records:
        assert record.alternatives or record.no_alternative, record.id
        for alt in record.alternatives:
            assert alt.reason
            assert alt.available or alt.needs, alt.label


def test_the_issue_alternatives_exist_and_only_the_load_path_one_waits_for_a_model_option(records):
    by_label = {a.label: a for a in alternatives(records)}
    for label in ("A-INFLOW:none", "A-MASS:counted_twice", "A-PANELS:cosine", "A-ROT:reversed", "A-EA:softer_1e7",
                  "A-LINK:delta3_frozen", "A-OMEGA:inertial", "A-INERTIA:off_on_rigid_blades",
                  "A-SPRINGS:unstrained_at_trim"):
        assert by_label[label].available, label
    assert {label for label, a in by_label.items() if not a.available} == {"A-LOADPATH:cuff_carries_centrifugal_force"}


def _value(v):
    return v.value[0] if isinstance(v, Distribution) and v.is_uniform else v


def test_chosen_values_are_those_of_the_paper_cases(records, paper):
    """The record's 'chosen' is what every paper sub-case has, wherever the field exists and is not swept."""
    for record in records:
        for key, chosen in record.chosen.items():
            for case in paper:
                if any(s.key == key for s in case.sweeps):
                    continue
                for sub in case.subcases:
                    value = model_value(sub, key)
                    if value is not None:
                        assert _value(value) == chosen, (record.id, key, sub.id)


def test_every_alternative_applies_cleanly_to_every_paper_case_it_applies_to(records, paper):
    applied = 0
    for alt in alternatives(records):
        for case in paper:
            if applicability(alt, case):
                continue
            altered = apply(alt, case)  # must load and validate (bounds, cross-field bounds)
            pairs = changed_subcases(alt, case, altered)
            assert pairs, (alt.label, case.id)  # an applicable alternative changes something
            for base, other in pairs:
                for key, value in alt.settings.items():
                    assert _value(model_value(other, key)) == value
                assert base.id == other.id
            applied += 1
    assert applied > 0


def test_an_alternative_on_a_swept_field_is_skipped_with_the_reason(records, paper):
    fig06 = next(c for c in paper if c.id == "fig06_rigid_rotor_wing")
    mass = next(a for a in alternatives(records) if a.label == "A-MASS:counted_twice")
    assert "sweeps airframe.modal.rotor_mass_accounting" in applicability(mass, fig06)


def _write(tmp_path, text):
    records = tmp_path / "assumptions.toml"
    records.write_text(text)
    shutil.copy(MARKDOWN_FILE, tmp_path / "ASSUMPTIONS.md")
    return records


def _all_but(record_id: str) -> str:
    """The packaged records without one of them (for a file that adds its own version of it)."""
    text = RECORDS_FILE.read_text()
    start = text.index(f'[[assumption]]\nid = "{record_id}"')
    end = text.find("[[assumption]]\nid", start + 1)
    return text[:start] + (text[end:] if end >= 0 else "")


BAD = [
    ('[[assumption]]\nid = "A-INFLOW"\nfields = ["aero.inflow"]\n[[assumption.alternative]]\nname = "x"\n'
     'reason = "r"\nset = { "aero.inflowz" = "none" }\n', "aero.inflowz", "unknown field"),
    ('[[assumption]]\nid = "A-INFLOW"\nfields = ["aero.inflow"]\n[[assumption.alternative]]\nname = "x"\n'
     'reason = "r"\nset = { "aero.inflow" = "vortex" }\n', "aero.inflow", "not allowed"),
    ('[[assumption]]\nid = "A-INFLOW"\nfields = ["aero.panel_count"]\n[[assumption.alternative]]\nname = "x"\n'
     'reason = "r"\nset = { "aero.panel_count" = 0 }\n', "aero.panel_count", "expected >= 1"),
    ('[[assumption]]\nid = "A-INFLOW"\nfields = ["aero.inflow"]\n[[assumption.alternative]]\nname = "x"\n'
     'reason = "r"\nset = { "aero.inflow" = "none" }\navailable = false\n', "needs", "non-empty string"),
    ('[[assumption]]\nid = "A-INFLOW"\nfields = ["aero.inflow"]\ncolour = "red"\nno_alternative = "n"\n',
     "colour", "unknown key"),
]


@pytest.mark.parametrize("record, key, problem", BAD)
def test_bad_records_name_the_file_the_key_and_the_problem(tmp_path, record, key, problem):
    path = _write(tmp_path, _all_but("A-INFLOW") + "\n" + record)
    with pytest.raises(CaseError) as caught:
        load_assumptions(path, tmp_path / "ASSUMPTIONS.md")
    message = str(caught.value)
    assert str(path) in message and key in message and problem in message, message


def test_an_id_not_in_assumptions_md_is_refused(tmp_path):
    path = _write(tmp_path, RECORDS_FILE.read_text() + '\n[[assumption]]\nid = "A-WHIM"\nno_alternative = "n"\n')
    with pytest.raises(CaseError, match="'A-WHIM' is not an assumption of ASSUMPTIONS.md"):
        load_assumptions(path, tmp_path / "ASSUMPTIONS.md")


def test_an_entry_of_assumptions_md_without_a_record_is_refused(tmp_path):
    path = _write(tmp_path, _all_but("A-PRECONE"))
    with pytest.raises(CaseError, match="no record for A-PRECONE"):
        load_assumptions(path, tmp_path / "ASSUMPTIONS.md")


def test_a_case_sweeping_the_alternative_pairs_its_members(records, paper):
    from cases.assumptions import swept_pair

    record = next(r for r in records if r.id == "A-MASS")
    fig06 = next(c for c in paper if c.id == "fig06_rigid_rotor_wing")
    chosen, other = swept_pair(record.alternatives[0], record.chosen, fig06)
    assert chosen.member == "rotor_mass_accounting=remove_lumped_mass"
    assert other.member == "rotor_mass_accounting=add_on_top"
    fig03 = next(c for c in paper if c.id == "fig03_single_load_path")
    assert swept_pair(record.alternatives[0], record.chosen, fig03) is None
