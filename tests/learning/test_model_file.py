import json
import zipfile

import numpy as np
import pytest

from turboshaft.errors import ModelFileError
from turboshaft.learning import BPNN, LSSVR, MRRLSSVR, RRLSSVR, load_model
from turboshaft.learning.model_file import META_SUM, _sha256, signed_metadata
from turboshaft.learning.synthetic import smooth_problem

NAMES = dict(input_names=["H", "Vx", "Ng", "Np"], output_names=["D_com", "D_gas", "D_pow"],
             input_units=["m", "m/s", "%", "%"], output_units=["1", "1", "1"])


@pytest.fixture(scope="module")
def fitted():
    X, Y = smooth_problem(n=200, d=4, seed=1)
    return X, {
        "LSSVR": LSSVR(gamma=1e3).fit(X, Y, **NAMES),
        "MRRLSSVR": MRRLSSVR(Q=40).fit(X, Y, **NAMES),
        "RRLSSVR": RRLSSVR(Q=25).fit(X, Y, **NAMES),
        "BPNN": BPNN(hidden_layer_sizes=(8,), max_iter=300).fit(X, Y, **NAMES),
    }


@pytest.mark.parametrize("name", ["LSSVR", "MRRLSSVR", "RRLSSVR", "BPNN"])
def test_round_trip_predicts_the_same(fitted, name, tmp_path):
    X, models = fitted
    model = models[name]
    path = model.save(tmp_path / "m", extra={"note": "test"})
    assert path.suffix == ".npz"
    back = load_model(path)
    assert type(back) is type(model)
    np.testing.assert_array_equal(back.predict(X[:20]), model.predict(X[:20]))
    np.testing.assert_array_equal(back.predict(X[3]), model.predict(X[3]))
    assert back.input_names_ == NAMES["input_names"] and back.output_units_ == ["1", "1", "1"]
    assert back.metadata_["extra"] == {"note": "test"}
    assert back.metadata_["training_envelope"]["H"] == [float(X[:, 0].min()), float(X[:, 0].max())]
    assert type(model).load(path).get_params() == model.get_params()
    with zipfile.ZipFile(path) as z:
        assert all(n.endswith(".npy") for n in z.namelist())


def _rewrite(src, dst, change_array=None, change_meta=None, fix_checksum=True):
    """Copy a model file, altering an array and/or the metadata (``fix_checksum``: and signing
    what was altered again, as a deliberate edit would, so that the checks behind the checksums
    are reached)."""
    with np.load(src, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files}
    meta = json.loads(members.pop("metadata").tobytes())
    digest = members.pop(META_SUM)
    if change_array:
        name, fn = change_array
        members[name] = fn(members[name])
        if fix_checksum:
            meta["arrays"][name].update(shape=list(members[name].shape), dtype=members[name].dtype.name,
                                        sha256=_sha256(members[name]))
    if change_meta:
        change_meta(meta)
    blob, signed = signed_metadata(meta)
    np.savez(dst, metadata=blob, **{META_SUM: signed if fix_checksum else digest}, **members)
    return dst


@pytest.fixture
def saved(fitted, tmp_path):
    return fitted[1]["MRRLSSVR"].save(tmp_path / "good.npz")


def test_truncated_file_is_refused(saved, tmp_path):
    data = saved.read_bytes()
    bad = tmp_path / "truncated.npz"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelFileError, match="damaged or truncated"):
        load_model(bad)


def test_not_a_model_file(tmp_path):
    p = tmp_path / "x.npz"
    p.write_text("hello")
    with pytest.raises(ModelFileError, match="not a readable model file"):
        load_model(p)
    with pytest.raises(ModelFileError, match="no such model file"):
        load_model(tmp_path / "missing.npz")
    np.savez(tmp_path / "plain.npz", a=np.zeros(3))
    with pytest.raises(ModelFileError, match="no 'metadata'"):
        load_model(tmp_path / "plain.npz")


def test_wrong_shapes_are_refused(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "shape.npz", change_array=("support_vectors", lambda a: a[:, :3]))
    with pytest.raises(ModelFileError, match="support_vectors has shape .* expected \\(n, 4\\)"):
        load_model(bad)
    bad = _rewrite(saved, tmp_path / "coef.npz", change_array=("dual_coef", lambda a: a[:-1]))
    with pytest.raises(ModelFileError, match="do not match"):
        load_model(bad)
    bad = _rewrite(saved, tmp_path / "listed.npz", change_array=("intercept", lambda a: a[:2]), fix_checksum=False)
    with pytest.raises(ModelFileError, match="intercept.*shape \\[2\\], expected \\[3\\]"):
        load_model(bad)


def test_nan_is_refused(saved, tmp_path):
    def poison(a):
        a = a.copy()
        a[0, 0] = np.nan
        return a

    bad = _rewrite(saved, tmp_path / "nan.npz", change_array=("dual_coef", poison))
    with pytest.raises(ModelFileError, match="dual_coef.*non-finite"):
        load_model(bad)


def test_altered_values_fail_the_checksum(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "sum.npz", change_array=("intercept", lambda a: a + 1.0), fix_checksum=False)
    with pytest.raises(ModelFileError, match="checksum"):
        load_model(bad)


@pytest.mark.parametrize("edit", [
    lambda m: m["params"].update(v=3 * m["params"]["v"]),
    lambda m: m.update(input_names=[m["input_names"][1], m["input_names"][0], *m["input_names"][2:]]),
    lambda m: m.update(output_names=[m["output_names"][1], m["output_names"][0], *m["output_names"][2:]]),
], ids=["kernel-width", "inputs-swapped", "outputs-swapped"])
def test_edited_metadata_fails_its_checksum(saved, tmp_path, edit):
    """Issue 33 (3): the arrays untouched, only the JSON edited — loaded and ran with E1 of
    101-488 % before the metadata had a checksum."""
    bad = _rewrite(saved, tmp_path / "meta.npz", change_meta=edit, fix_checksum=False)
    with pytest.raises(ModelFileError, match="metadata fails its checksum"):
        load_model(bad)
    with np.load(bad, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files if k != META_SUM}
    np.savez(tmp_path / "unsigned.npz", **members)
    with pytest.raises(ModelFileError, match="metadata has no checksum"):
        load_model(tmp_path / "unsigned.npz")


def test_every_shipped_model_file_is_signed():
    from turboshaft.estimation.registry import METHODS, shipped_model_path

    for name, m in METHODS.items():
        if m.model_file:
            assert load_model(shipped_model_path(name)).metadata_["format_version"] == 2


def test_wrong_version_and_format_are_refused(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "v.npz", change_meta=lambda m: m.update(format_version=99))
    with pytest.raises(ModelFileError, match="format version 99 is not supported"):
        load_model(bad)
    bad = _rewrite(saved, tmp_path / "f.npz", change_meta=lambda m: m.update(format="other"))
    with pytest.raises(ModelFileError, match="expected 'turboshaft-model'"):
        load_model(bad)
    bad = _rewrite(saved, tmp_path / "e.npz", change_meta=lambda m: m.update(estimator="SVC"))
    with pytest.raises(ModelFileError, match="unknown estimator 'SVC'"):
        load_model(bad)


def test_wrong_estimator_class_is_refused(saved):
    with pytest.raises(ModelFileError, match="holds a MRRLSSVR, expected a LSSVR"):
        LSSVR.load(saved)


def test_pickled_members_are_refused(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "pickle.npz")
    with np.load(bad, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files}
    members["evil"] = np.array([{"a": 1}], dtype=object)
    np.savez(tmp_path / "pickle2.npz", **members)
    with pytest.raises(ModelFileError):
        load_model(tmp_path / "pickle2.npz")


def test_an_array_header_claiming_huge_shapes_is_refused_before_allocation(saved, tmp_path):
    """A .npy header that says 1e12 elements in a small member: refused from the header."""
    bad = tmp_path / "huge.npz"
    with zipfile.ZipFile(saved) as zin, zipfile.ZipFile(bad, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == "dual_coef.npy":
                header = "{'descr': '<f8', 'fortran_order': False, 'shape': (1000000, 1000000), }"
                header = header + " " * (118 - len(header)) + "\n"
                data = b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header.encode() + b"\0" * 64
            zout.writestr(info.filename, data)
    with pytest.raises(ModelFileError, match="claims shape \\(1000000, 1000000\\)"):
        load_model(bad)


def test_a_member_that_inflates_to_gigabytes_is_refused_unread(saved, tmp_path):
    """A small compressed member that would inflate past the per-member bound."""
    bomb = tmp_path / "bomb.npz"
    with zipfile.ZipFile(saved) as zin, zipfile.ZipFile(bomb, "w", compression=zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            zout.writestr(info.filename, zin.read(info))
        with zout.open("padding.npy", "w", force_zip64=True) as f:
            chunk = b"\0" * (16 * 2**20)
            for _ in range(17):                       # 272 MiB of zeros, a few hundred KiB compressed
                f.write(chunk)
    assert bomb.stat().st_size < 2 * 2**20
    with pytest.raises(ModelFileError, match="would inflate to"):
        load_model(bomb)


def test_deep_json_and_bad_parameters_are_model_file_errors(saved, tmp_path):
    deep = tmp_path / "deep.npz"
    with np.load(saved, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files}
    members["metadata"] = np.frombuffer(b"[" * 100000 + b"]" * 100000, dtype=np.uint8)
    np.savez(deep, **members)
    with pytest.raises(ModelFileError, match="not valid JSON"):
        load_model(deep)
    for key, value, message in (("gamma", 0.0, "gamma must be a positive number"),
                                ("v", float("nan"), "v \\(kernel width\\) must be a positive number"),
                                ("v", "wide", "inconsistent model file: TypeError"),
                                ("Q", 0, "Q \\(number of support vectors\\) must be a positive integer"),
                                ("jitter", -1.0, "jitter must be >= 0"),
                                ("nonsense", 1.0, "inconsistent model file")):
        bad = _rewrite(saved, tmp_path / f"p-{key}.npz", change_meta=lambda m: m["params"].update({key: value}))
        with pytest.raises(ModelFileError, match=message):
            load_model(bad)
