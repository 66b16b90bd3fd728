"""The fingerprint of an .npz: without its CPU times, and the same whether taken
from the arrays as they are saved or from the file read back."""
import numpy as np
import pytest

from pqrep import provenance


def arrays(cpu):
    return {"Q": np.arange(24, dtype=np.float64).reshape(2, 3, 4), "steps": np.array([5, 9]),
            "cpu_seconds": np.array(cpu), "params": np.array('{"seed": 0}')}


def test_fingerprint_at_save_equals_the_file_read_back(tmp_path):
    path = tmp_path / "run.npz"
    provenance.save_npz(path, arrays([0.5, 1.5]))
    remembered = provenance.fingerprint(path)
    provenance._FINGERPRINTS.clear()
    assert provenance.fingerprint(path) == remembered
    assert provenance.sha256(path) != remembered


def test_fingerprint_taken_at_save_outlives_a_touch_not_a_change(tmp_path, monkeypatch):
    """Snakemake touches every output after its job: the fingerprint taken at
    save is still used (nothing is decompressed again); new bytes are read."""
    import os
    path = tmp_path / "run.npz"
    provenance.save_npz(path, arrays([0.5, 1.5]))
    remembered = provenance.fingerprint(path)
    os.utime(path, (1e9, 1e9))
    monkeypatch.setattr(provenance, "_fingerprint", lambda p: pytest.fail("read again"))
    assert provenance.fingerprint(path) == remembered
    monkeypatch.undo()
    changed = arrays([0.5, 1.5])
    changed["steps"][0] = 6
    np.savez(path, **changed)  # other bytes under the same name
    assert provenance.fingerprint(path) != remembered


def test_fingerprint_ignores_cpu_seconds_only(tmp_path):
    a, b, c = tmp_path / "a.npz", tmp_path / "b.npz", tmp_path / "c.npz"
    provenance.save_npz(a, arrays([0.5, 1.5]))
    provenance.save_npz(b, arrays([0.7, 2.5]))
    changed = arrays([0.5, 1.5])
    changed["steps"][1] = 10
    provenance.save_npz(c, changed)
    assert provenance.fingerprint(a) == provenance.fingerprint(b) != provenance.fingerprint(c)


def test_artefacts_get_the_usual_permissions(tmp_path):
    """Written through a temporary file, yet readable by the group and others
    as any file the user makes (mkstemp alone gives 0600)."""
    import os
    path = tmp_path / "run.npz"
    provenance.save_npz(path, arrays([0.5]))
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
