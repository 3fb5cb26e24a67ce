"""Every ready spec under studies/specs/ parses with its study's own loader, so a typo in a
spec fails here rather than hours into a study."""

import pytest

from studies import ablation
from studies.specs import SPEC_DIR, load_spec, spec_names

READY = [(d.name, n) for d in sorted(p for p in SPEC_DIR.iterdir() if p.is_dir()) for n in spec_names(d.name)]


def test_there_are_ready_specs():
    assert len(READY) >= 20 and {"viscosity", "stability", "ablation"} <= {s for s, _ in READY}


@pytest.mark.parametrize("study,name", READY, ids=[f"{s}/{n}" for s, n in READY])
def test_a_ready_spec_parses(study, name):
    spec = ablation.load_spec(name) if study == "ablation" else load_spec(study, name)
    assert spec is not None
