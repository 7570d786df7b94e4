"""How a scene reaches the workers of a distributed render.

A ``SceneBundle`` is either *shipped* (the bytes of every file the scene's load read, recorded
by the loader itself on the client, ``_nearfar.load_recording_files``) or *shared* (a path that
every worker can read, e.g. on a cluster file system). The client scatters the bundle once to
every worker; a worker writes a shipped bundle's files under a private temporary folder, at
their absolute client paths, and loads the scene from there, so that relative references inside
the scene (meshes, textures, includes) resolve to the shipped copies. Absolute paths inside a
scene file are not remapped: such scenes need ``shared``. A worker keeps the scenes it loaded,
keyed by the bundle's digest (the same bundle is loaded once per worker process).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import threading
from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

from .. import _nearfar


@dataclass(frozen=True)
class SceneBundle:
    digest: str                              # sha256 over the kind, paths and bytes
    scene_path: str                          # absolute; for dict scenes the base folder
    files: Dict[str, bytes] = field(default_factory=dict, repr=False)  # shipped: absolute path -> bytes
    shared: bool = False                     # True: workers read scene_path themselves
    dict_text: Optional[str] = None          # scenes from load_dict: the JSON text

    @property
    def shipped_bytes(self) -> int:
        return sum(len(b) for b in self.files.values()) + len((self.dict_text or "").encode())


def _digest(kind: str, scene_path: str, files: Dict[str, bytes], dict_text: Optional[str]) -> str:
    h = hashlib.sha256()
    for part in (kind, scene_path, dict_text or ""):
        h.update(part.encode())
        h.update(b"\0")
    for path in sorted(files):
        h.update(path.encode())
        h.update(b"\0")
        h.update(hashlib.sha256(files[path]).digest())
    return h.hexdigest()


def make_bundle(scene, shared_path: Optional[str] = None) -> Tuple[SceneBundle, "_nearfar.Scene"]:
    """The bundle of ``scene`` (a path, or a Scene from nearfar.load / load_dict) and the scene
    as loaded on the client. ``shared_path``: the path under which the workers read the scene
    file instead (nothing shipped)."""
    dict_source = getattr(scene, "_dict_source", None) if not isinstance(scene, (str, os.PathLike)) else None
    if shared_path is not None:
        if dict_source is not None:
            raise ValueError("shared_path needs a scene file, not a scene made by load_dict")
        local = os.fspath(scene) if isinstance(scene, (str, os.PathLike)) else scene.source
        client_scene = _nearfar.load(os.path.abspath(local))
        path = os.fspath(shared_path)
        return SceneBundle(_digest("shared", path, {}, None), path, shared=True), client_scene
    if dict_source is not None:
        text, base_dir = dict_source
        base = os.path.abspath(base_dir)
        client_scene, files = _nearfar.load_recording_files(base, text)
        return _shipped(base, files, text), client_scene
    path = os.fspath(scene) if isinstance(scene, (str, os.PathLike)) else scene.source
    if path == "<dict>" or not os.path.isfile(path):
        raise ValueError(f"cannot ship scene {path!r} to workers: it is not a file on this machine")
    path = os.path.abspath(path)
    client_scene, files = _nearfar.load_recording_files(path, None)
    return _shipped(path, files, None), client_scene


def _shipped(scene_path: str, files, dict_text: Optional[str]) -> SceneBundle:
    data: Dict[str, bytes] = {}
    for f in files:
        with open(f, "rb") as fh:
            data[f] = fh.read()
    return SceneBundle(_digest("shipped", scene_path, data, dict_text), scene_path, data, dict_text=dict_text)


# Worker side ------------------------------------------------------------------------------------

_SCENES: Dict[str, "_nearfar.Scene"] = {}
_FOLDERS: Dict[str, str] = {}
_LOCK = threading.Lock()
_MAX_SCENES = 2


def _inside(root: str, absolute: str) -> str:
    return os.path.join(root, absolute.lstrip(os.sep))


def load_bundle(bundle: SceneBundle) -> "_nearfar.Scene":
    """The bundle's scene on this process (loaded once per digest; the oldest of more than
    ``_MAX_SCENES`` is dropped with its folder)."""
    with _LOCK:
        scene = _SCENES.get(bundle.digest)
        if scene is not None:
            return scene
        if bundle.shared:
            scene = _nearfar.load(bundle.scene_path)
        else:
            root = tempfile.mkdtemp(prefix="nearfar-scene-")
            for path, data in bundle.files.items():
                target = _inside(root, path)
                os.makedirs(os.path.dirname(target), exist_ok=True)
                with open(target, "wb") as fh:
                    fh.write(data)
            where = _inside(root, bundle.scene_path)
            if bundle.dict_text is not None:
                os.makedirs(where, exist_ok=True)
                scene = _nearfar.load_json_text(bundle.dict_text, where)
            else:
                scene = _nearfar.load(where)
            _FOLDERS[bundle.digest] = root
        _SCENES[bundle.digest] = scene
        while len(_SCENES) > _MAX_SCENES:
            old = next(iter(_SCENES))
            del _SCENES[old]
            folder = _FOLDERS.pop(old, None)
            if folder:
                shutil.rmtree(folder, ignore_errors=True)
        return scene
