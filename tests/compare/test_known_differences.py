"""cases/data/paper/known_differences.toml: every entry names real paper sub-cases, each once, with its cause and
evidence; a malformed file is refused naming the entry and the problem."""

import pytest

from cases import paper_cases
from compare.known_differences import KnownDifferenceError, load_known_differences


def test_the_paper_file_names_only_real_subcases_and_none_today():
    # every paper sub-case passes parity (whirlpair reproduce --check parity); a new entry names real ones
    subcases = {s.id for case in paper_cases() for s in case.subcases}
    assert load_known_differences(known_subcases=subcases) == {}


def test_an_entry_gives_each_of_its_subcases_its_cause_and_evidence(tmp_path):
    path = tmp_path / "known.toml"
    path.write_text('[[difference]]\nsubcases = ["a", "b"]\ncause = " the cause "\nevidence = "the runs"\n')
    known = load_known_differences(path, known_subcases={"a", "b", "c"})
    assert set(known) == {"a", "b"} and known["a"] is known["b"]
    assert (known["a"].subcases, known["a"].cause, known["a"].evidence) == (("a", "b"), "the cause", "the runs")


@pytest.mark.parametrize("text,problem", [
    ('[[difference]]\nsubcases = ["a"]\ncause = "x"\n', "missing evidence"),
    ('[[difference]]\nsubcases = ["a"]\ncause = "x"\nevidence = "y"\nwhy = "z"\n', "unknown field(s) why"),
    ('[[difference]]\nsubcases = []\ncause = "x"\nevidence = "y"\n', "non-empty list"),
    ('[[difference]]\nsubcases = ["a", "a"]\ncause = "x"\nevidence = "y"\n', "a is listed twice"),
    ('[[difference]]\nsubcases = ["nosuch"]\ncause = "x"\nevidence = "y"\n', "no sub-case 'nosuch'"),
])
def test_a_malformed_file_is_refused_naming_the_entry(tmp_path, text, problem):
    path = tmp_path / "known.toml"
    path.write_text(text)
    with pytest.raises(KnownDifferenceError, match="known.toml: difference #1: ") as caught:
        load_known_differences(path, known_subcases={"a"})
    assert problem in str(caught.value)
