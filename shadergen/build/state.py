"""What the last build of one manifest left behind, kept in the cache: a small build-wide
record and one part per surface, each with the stat index of its files and how each of
its variants was placed.

A variant's placement (its programs, the file that owns each, the hash of the
reflection written for it, its manifest entry as written) is a function of its
cache key and of which files own its programs; when both are as recorded and the
files on disk still hash as recorded (stat data first), there is nothing to
encode and nothing to write.  The state is a cache like the entries: missing,
unreadable or written by another Python, the build hashes and renders everything,
with the same output.

Why parts: a build looks at one surface at a time, so it holds one surface's
records at a time and memory stays flat in the number of surfaces; a build that
changed one surface rewrites one part.  Parts are `marshal` data (the fastest
format Python reads; it is tied to the interpreter's version, which the file name
carries, so another Python just starts afresh).  One state folder per manifest
path, so builds into different folders (or parts of one folder) sharing a cache
keep apart.

Why stamps: parts are too slow for the common case, a surface nothing touched (two
part reads and ~30 stat calls through the index, ~0.8 ms).  The build-wide record
also keeps, per surface, a *stamp*: its request key, the stat data of every file it
read and wrote, folded into one digest, and what placing it registers (its programs'
owners, its manifest fingerprint).  A surface whose files all stat as stamped is
decided by one stat loop: its part is not loaded and it is not placed again.  Any
difference (a touch, an edit, a deleted output) sends the surface down the part path,
where content hashes decide.  A stamp is made only from the part's index entries, so
it never trusts a file the index would hash: nothing modified within RACY_NS of the
build's start ("racy git"), except the build's own writes.  The record also keeps
the keyword sets each surface file declared (its Keywords block), under the file's
stat data, so that listing a project's requests reads no surface file either.
"""

from __future__ import annotations

import hashlib
import marshal
import os
import struct
import sys
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

from shadergen.semantics.keywords import Keywords, KeywordSet
from shadergen.util.atomic import write_atomically
from shadergen.util.hashing import StatIndex, combine

FORMAT = "shadergen-state/3"
_PYTHON = f"py{sys.version_info[0]}{sys.version_info[1]}"


def _read(path: Path) -> dict | None:
    try:
        data = marshal.loads(path.read_bytes())
    except (OSError, ValueError, EOFError, TypeError):
        return None
    return data if isinstance(data, dict) and data.get("format") == FORMAT else None


_SIGNATURE = struct.Struct("<QqqQ")  # size, mtime_ns, ctime_ns, inode: StatIndex's order


class Stamp(NamedTuple):
    """What decides that a surface is as the last build left it, and what placing it
    again would register (`place.py` replays it).  Kept for every surface in memory,
    so names are relative to the surface's folder and interned: the same few names
    recur in every surface (`gbuffer.static.json`), held once."""

    request_key: str
    fingerprint: str        # its manifest fingerprint (manifest.py)
    digest: bytes           # of the stat data of `inputs` and of `outputs`
    inputs: tuple[str, ...]   # files its variants read, as they name them
    outputs: tuple[str, ...]  # files its placement wrote, in OUT/<surface>/
    # per program, in placement order: its key (all in one string, space-separated),
    # its own file (in OUT/<surface>/) and the file that owns it ("": its own)
    keys: str
    owns: tuple[str, ...]
    owners: tuple[str, ...]
    variants: int

    def programs(self, surface: str) -> Iterator[tuple[str, str, str]]:
        """(key, own file, owner) of each program, in placement order, relative to OUT."""
        prefix = surface + "/"
        keys = self.keys.split(" ") if self.keys else []
        for key, own, owner in zip(keys, self.owns, self.owners, strict=True):
            own = prefix + own
            yield key, own, owner or own


def stat_digest(inputs: Iterable[bytes], outputs: Iterable[bytes]) -> bytes:
    """One digest of packed stat data (`signature`), inputs first."""
    return hashlib.blake2b(b"".join(inputs) + b"/" + b"".join(outputs),
                           digest_size=16).digest()


def signature(path: str) -> bytes:
    """The file's stat data, packed (empty when it is missing)."""
    try:
        st = os.stat(path)
    except OSError:
        return b""
    return _SIGNATURE.pack(st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino)


@dataclass
class SurfaceState:
    """One surface's part: the stat index of the files its variants read and wrote, and
    each variant's placement record (variant key -> record)."""

    path: Path | None                      # None: not kept
    index: StatIndex
    placed: dict[str, dict[str, Any]] = field(default_factory=dict)
    # a copy of the surface's cache record: [its key, files read, what it produced]
    record: list = field(default_factory=list)
    _loaded: tuple = ()

    def known(self, request_key: str) -> tuple[dict[str, str], object] | None:
        """The cache record of `request_key` as kept here (one file fewer to read)."""
        if len(self.record) == 3 and self.record[0] == request_key and \
                isinstance(self.record[1], dict):
            return self.record[1], self.record[2]
        return None

    def wrote(self) -> set[str]:
        """Every output file (relative to OUT) the last placement of this surface wrote."""
        return {name for record in self._loaded[0].values() for name, _ in record["wrote"]} \
            if self._loaded else set()

    def stamp(self, surface: str, request_key: str, fingerprint: str, inputs: Iterable[str],
              outputs: Iterable[str], folder: str,
              programs: Iterable[tuple[str, str, str]], variants: int) -> Stamp | None:
        """The surface's stamp from its index entries (`outputs` and `programs`' files:
        relative to `folder`, OUT, absolute, ending in a separator); None when a file has
        no entry (racy, or missing): it is hashed next time."""
        entries = self.index.entries
        prefix = surface + "/"
        inputs = tuple(inputs)
        outputs = tuple(outputs)
        if not all(name.startswith(prefix) for name in outputs):
            return None
        packed: list[list[bytes]] = [[], []]
        for names, under, out in ((inputs, "", packed[0]), (outputs, folder, packed[1])):
            for name in names:
                entry = entries.get(self.index.key(under + name))
                if entry is None:
                    return None
                out.append(_SIGNATURE.pack(*entry[:4]))
        keys, owns, owners = [], [], []
        for key, own, owner in programs:
            if not own.startswith(prefix) or " " in key:
                return None
            keys.append(key)
            owns.append(sys.intern(own[len(prefix):]))
            owners.append("" if owner == own else owner)
        # interned: marshal then writes each name once and loads it as one object
        return Stamp(request_key, fingerprint, stat_digest(*packed), inputs,
                     tuple(sys.intern(name[len(prefix):]) for name in outputs),
                     " ".join(keys), tuple(owns), tuple(owners), variants)

    def save(self) -> None:
        """Write the part when it changed."""
        if self.path is None or (not self.index.changed and
                                 self._loaded == (self.placed, self.record)):
            return
        write_atomically(self.path, marshal.dumps(
            {"format": FORMAT, "files": self.index.entries, "placed": self.placed,
             "record": self.record}))


@dataclass
class BuildState:
    """The build-wide record: the stat index of files every surface shares (templates,
    the manifest, a scene), the manifest's fingerprint and hash, the surfaces placed."""

    path: Path | None                      # None: no cache, nothing kept
    index: StatIndex = field(default_factory=StatIndex)
    manifest: list[str] = field(default_factory=list)  # its data's hash, its file's hash
    # per surface placed last time, in manifest order: [name, fingerprint, where its
    # variants and files are in the manifest (byte offsets: start, end, start, end)]
    surfaces: list[list] = field(default_factory=list)
    stamps: dict[str, Stamp] = field(default_factory=dict)  # surface name -> its stamp
    # surface file -> [its signature, the names of each keyword set it declares]
    keywords: dict[str, list] = field(default_factory=dict)
    _loaded: tuple = ()
    _stamped: bool = False  # a stamp was set or dropped
    _seen: dict[str, bytes] = field(default_factory=dict)  # this run: input -> signature
    _declared: dict[str, list] = field(default_factory=dict)  # this run's `keywords`

    @classmethod
    def load(cls, cache_folder: Path | None, manifest: Path) -> BuildState:
        if cache_folder is None:
            return cls(None)
        path = cache_folder / "state" / f"{combine(os.path.abspath(manifest))[:24]}.{_PYTHON}"
        data = _read(path / "build")
        if data is None or not isinstance(data.get("files"), dict):
            return cls(path)
        try:
            stamps = {name: Stamp(*stamp) for name, stamp in data["stamps"].items()}
            keywords = dict(data["keywords"])
        except (TypeError, AttributeError, KeyError, ValueError):
            stamps, keywords = {}, {}
        state = cls(path, StatIndex(data["files"]), list(data["manifest"]),
                    list(data["surfaces"]), stamps, keywords)
        state._loaded = (list(state.manifest), list(state.surfaces), keywords)
        return state

    def unchanged(self, surface: str, request_key: str, folder: str) -> Stamp | None:
        """The surface's stamp when its key is `request_key` and every file it read and
        wrote stats as stamped (`folder`: OUT, absolute, ending in a separator)."""
        stamp = self.stamps.get(surface)
        if stamp is None or stamp.request_key != request_key:
            return None
        inputs = [self._signature(name) for name in stamp.inputs]
        under = folder + surface + "/"
        if stat_digest(inputs, [signature(under + name) for name in stamp.outputs]) \
                != stamp.digest:
            return None
        return stamp

    def _signature(self, name: str) -> bytes:
        """An input's signature, looked at once per run (an include many surfaces read)."""
        found = self._seen.get(name)
        if found is None:
            found = self._seen[name] = signature(name)
        return found

    def declared_keywords(self, path: Path, read: Callable[[Path], Keywords]) -> Keywords:
        """The keyword sets the surface file declares: as recorded while it stats the same,
        else `read` from it (and recorded unless it was modified within RACY_NS)."""
        name = str(path)
        found = self._signature(name)
        known = self.keywords.get(name)
        if known is not None and known[0] == found and found:
            self._declared[name] = known
            return Keywords(tuple(KeywordSet(tuple(names)) for names in known[1]))
        keywords = read(path)
        if found and _SIGNATURE.unpack(found)[1] < self.index.racy_after:
            self._declared[name] = [found, [list(s.names) for s in keywords.sets]]
        return keywords

    def restamp(self, surface: str, stamp: Stamp | None) -> None:
        """Keep the surface's new stamp (None: it has none)."""
        if self.path is None:
            return
        if stamp is None:
            if self.stamps.pop(surface, None) is not None:
                self._stamped = True
        elif self.stamps.get(surface) != stamp:
            self.stamps[surface] = stamp
            self._stamped = True

    def part(self, surface: str) -> SurfaceState:
        """The surface's part as the last build left it (empty when there is none)."""
        if self.path is None:
            return SurfaceState(None, StatIndex(memo=self.index.memo))
        path = self.path / f"{surface}.part"
        data = _read(path)
        if data is None or not isinstance(data.get("files"), dict) or \
                not isinstance(data.get("placed"), dict):
            return SurfaceState(path, StatIndex(memo=self.index.memo))
        placed = data["placed"]
        record = data.get("record")
        record = record if isinstance(record, list) else []
        return SurfaceState(path, StatIndex(data["files"], memo=self.index.memo),
                            placed, record, (dict(placed), list(record)))

    def forget(self, surfaces: set[str]) -> None:
        """Drop the parts of surfaces this build no longer places."""
        if self.path is None:
            return
        for surface in surfaces:
            (self.path / f"{surface}.part").unlink(missing_ok=True)
            self.restamp(surface, None)

    def save(self) -> None:
        """Write the build-wide record when it changed (a no-op build writes nothing)."""
        if self.path is None:
            return
        if self._declared:  # requests were listed here: keep the files this run listed
            self.keywords = self._declared
        if not self.index.changed and not self._stamped and \
                self._loaded == (self.manifest, self.surfaces, self.keywords):
            return
        write_atomically(self.path / "build", marshal.dumps(
            {"format": FORMAT, "files": self.index.entries, "manifest": self.manifest,
             "surfaces": self.surfaces,
             "stamps": {name: tuple(stamp) for name, stamp in self.stamps.items()},
             "keywords": self.keywords}))
