"""``backend="native"``: the model's ``pydy-gen --python`` crate built by cargo, cached by
content hash.

The crate is written into ``CACHE/<module>/crate`` (``<module>`` is ``pydy_rs_<hash>``, the
hash of the exported DAG, the pydy-rs version and the pydy-codegen sources) and built with
``cargo build --release`` into the shared ``CACHE/target``; the library is copied to ``CACHE/<module>/<module>.so``
(atomically), which is what later runs load: the same model is never built twice. ``CACHE``
is ``cache_dir``, else ``$PYDY_RS_CACHE``, else ``~/.cache/pydy_rs``; the cargo target
directory is ``$PYDY_RS_CARGO_TARGET_DIR`` if set (so several caches can share compiled
dependencies), else ``CACHE/target``.
"""

import importlib.machinery
import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path


def cache_root(cache_dir=None):
    if cache_dir is not None:
        return Path(cache_dir)
    env = os.environ.get("PYDY_RS_CACHE")
    if env:
        return Path(env)
    return Path.home() / ".cache" / "pydy_rs"


def _import(name, path):
    if name in sys.modules:
        return sys.modules[name]
    loader = importlib.machinery.ExtensionFileLoader(name, str(path))
    spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    sys.modules[name] = module
    return module


def library_name(name):
    if sys.platform == "darwin":
        return f"lib{name}.dylib"
    if sys.platform == "win32":
        return f"{name}.dll"
    return f"lib{name}.so"


def load(model, cache_dir=None, cargo=None):
    """The native module of ``model`` (a ``_core.Model``), built unless cached."""
    root = cache_root(cache_dir)
    name = model.module_name
    home = root / name
    so = home / (name + (".pyd" if sys.platform == "win32" else ".so"))
    if so.is_file():
        return _import(name, so)
    crate = home / "crate"
    home.mkdir(parents=True, exist_ok=True)
    model.write_native_crate(str(crate))
    target = Path(os.environ.get("PYDY_RS_CARGO_TARGET_DIR") or root / "target")
    cargo = cargo or os.environ.get("CARGO", "cargo")
    env = dict(os.environ, CARGO_TARGET_DIR=str(target))
    env.pop("CARGO_ENCODED_RUSTFLAGS", None)
    done = subprocess.run(
        [cargo, "build", "--release", "--quiet", "--manifest-path", str(crate / "Cargo.toml")],
        env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"cargo build of the native module {name} failed:\n{done.stderr}")
    built = target / "release" / library_name(name)
    tmp = so.with_suffix(".tmp")
    shutil.copyfile(built, tmp)
    os.replace(tmp, so)
    return _import(name, so)
