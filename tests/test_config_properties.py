"""Property tests: no input, however strange, raises anything but the project's own errors."""

from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from engine.config import check_paths
from engine.config.locate import validate_document
from engine.config.tree import FAMILIES, ROOT_FILES
from engine.config.yaml_loader import Document, YamlProblem, load_document

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
)
keys = st.one_of(
    st.sampled_from(
        [
            "roles",
            "areas",
            "offset",
            "name",
            "features",
            "colors",
            "profiles",
            "strategies",
            "kicks",
            "mean",
            "sd",
            "model",
            "participants",
            "action",
            "kick",
            "trigger",
            "ball",
            "min",
        ]
    ),
    st.text(min_size=1, max_size=8),
)
yaml_data = st.recursive(
    scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=4), st.dictionaries(keys, children, max_size=5)
    ),
    max_leaves=25,
)


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=300))
def test_arbitrary_text_never_crashes_the_loader(text):
    try:
        load_document(Path("x.yaml"), text=text)
    except YamlProblem as exc:
        assert exc.error.file == "x.yaml"


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted({**FAMILIES, **ROOT_FILES})), yaml_data)
def test_arbitrary_yaml_data_gives_errors_not_exceptions(family, data):
    model = {**FAMILIES, **ROOT_FILES}[family]
    doc = Document("x.yaml", data)
    result, errors = validate_document(doc, model, {"names": {"half_length": 4.5}})
    assert (result is None) == bool(errors)
    for e in errors:
        assert e.file == "x.yaml" and e.message


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(family=st.sampled_from(sorted(FAMILIES)), data=yaml_data)
def test_arbitrary_yaml_files_in_a_tree_give_errors_not_exceptions(tree, family, data):
    p = tree / family / "fuzz.yaml"
    p.write_text(yaml.safe_dump(data))
    for e in check_paths([p]):
        assert e.message
