"""Robot contact candidates for a parallel-jaw gripper: antipodal surface pairs within the jaws' opening.

How they are made (in the object frame, then placed in the world by the object's pose):

1. Entry points are sampled on the surface, area-weighted, about one per `spacing`² (default 2 cm
   spacing, so ~6 500 samples on the table), with a `numpy.random.Generator` from `seed`. Only faces
   whose outward normal n has n·c > 0 for a fixed generic direction c are sampled: the opposite face of
   a pair would give the same grasp with the axis reversed.
2. From each entry point a ray goes inward along −n; where it leaves the object is the exit point.
   The pair is antipodal when the exit face's normal is within `antipodal_angle` of −(−n) = n's
   opposite (flat pads squeeze along a line inside both friction cones) and the jaw width
   |exit − entry| lies in [`MIN_WIDTH`, `max_opening`].
3. The fingers must reach round the feature: from the midpoint, 8 rays perpendicular to the closing
   axis look for the nearest way out; it must be within `finger_depth` (default 4 cm), and along it
   the two jaws' paths (rays from just outside both contacts) must stay free up to that edge plus
   `JAW_MARGIN`. Its reverse is the approach direction. This keeps a table top's rim (not its middle
   nor where a leg joins), legs, rails, plank edges, a crate's top rim.
4. The pads must lie on the material, on both sides: each jaw's pad face (`pad_length` along the
   approach, `pad_width` across it, centred on the contact point, i.e. the TCP is the pads' centre) is
   divided into `PAD_CELLS` × `PAD_CELLS` cells and a ray is cast at every cell corner, along the
   closing axis from `PAD_STANDOFF` outside the contact plane toward the face. A corner is over
   material when its ray's first hit lies within `[contact].pad_tolerance` (default 5 mm: the pad's
   compliance, and round legs under a flat pad) of the contact plane; a miss, a far hit (the pad
   overhangs an edge) or a near one (material stands proud of the contact plane) is not. A cell counts
   when its four corners do, so for a convex patch of material the count is a lower bound of the
   area under the pad; a candidate is kept when both pads have at least `[contact].pad_coverage`
   (default 0.9) of their cells over material. On the table this drops the rim contacts within about
   1 cm (half a pad) of the top's edge, and those whose pad would overhang a leg's side.
5. Candidates whose contact point is closer than `clearance` (default 0.15 m) to a hand are dropped.

Rays are cast by trimesh, through Embree (`embreex`) when installed: 20–80 ms per built-in, against
1–3 s for trimesh's pure-numpy fallback, which also misses some exits on thin cylinders. Steps 1–4
depend on the object only and are cached in memory per (mesh, settings), 1 ms after the first call;
step 5 is per call. With the default settings and no hands the built-ins give: table 749,
chair 409, plank 409, stool 335, crate 162 candidates (1 092, 723, 511, 411, 195 without step 4).
Step 4 casts 2 × 121 rays a candidate: about 100 ms more on the table's first call.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib

import numpy as np
import trimesh

from cell.contact.hands import Hands, check_hands
from cell.errors import GraspSettingsError, NoCandidates
from cell.geometry import cross, perpendicular_basis
from cell.settings import ContactSettings

#: Narrowest jaw width accepted, m: thinner slivers are mesh artefacts, not graspable features.
MIN_WIDTH = 0.002
#: Most surface samples one call may draw (step 1): about 0.5 GB of ray temporaries at the bound.
#: The table at 2 mm spacing draws about 0.3 million.
MAX_SAMPLES = 2_000_000
#: Ray origins are moved this far (m) off the surface so a ray does not hit the face it starts on.
RAY_OFFSET = 1e-6
#: Faces with n·SIDE > 0 are sampled (step 1); generic so no axis-aligned face is orthogonal to it.
SIDE = np.array([0.5773, 0.5774, 0.5775]) / np.linalg.norm([0.5773, 0.5774, 0.5775])
#: Number of perpendicular directions tried for the fingers' approach (step 3).
N_APPROACH = 8
#: The jaws' paths must be free this far (m) beyond the feature's edge (step 3).
JAW_MARGIN = 0.005
#: Each pad face is split into this many cells along each side; rays at their corners (step 4).
PAD_CELLS = 10
#: The pad rays start this far (m) outside the contact plane (step 4).
PAD_STANDOFF = 0.01


@dataclasses.dataclass(frozen=True)
class Jaws:
    """What the candidates need to know of a parallel gripper (m): its largest inner opening, how far
    the fingers reach round a feature (`finger_depth`: the palm's depth behind the TCP less the
    collision margin), and the pad face: `pad_length` along the approach, `pad_width` across it."""

    max_opening: float = 0.08
    finger_depth: float = 0.04
    pad_length: float = 0.02
    pad_width: float = 0.02

    def __post_init__(self):
        for name in ("max_opening", "finger_depth", "pad_length", "pad_width"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) \
                    or value <= 0.0:
                raise GraspSettingsError(f"Jaws.{name}: {value!r} m; expected a finite length > 0 m")


@dataclasses.dataclass(frozen=True, eq=False)
class Candidates:
    """Robot contact candidates, world frame, m.

    points : (n, 3) float, contact point midway between the jaws
    normals : (n, 3) float, outward unit surface normal at the entry point
    axes : (n, 3) float, unit closing axis, from the entry point to the exit point
    widths : (n,) float, jaw width needed, m
    approaches : (n, 3) float, unit direction the gripper moves along to reach the contact
        (perpendicular to the axis, pointing from outside into the feature)
    """

    points: np.ndarray
    normals: np.ndarray
    axes: np.ndarray
    widths: np.ndarray
    approaches: np.ndarray

    def __len__(self) -> int:
        return len(self.widths)

    def take(self, index) -> Candidates:
        """The candidates at `index` (int array or boolean mask)."""
        return Candidates(*(_frozen(getattr(self, f.name)[index]) for f in dataclasses.fields(self)))


def generate_candidates(obj, hands, *, jaws: Jaws = Jaws(), settings: ContactSettings = ContactSettings(),
                        antipodal_angle=np.radians(15.0), seed=0) -> Candidates:
    """Antipodal robot contacts on `obj` (a `GraspObject`) at least `settings.clearance` from both hands.

    hands : `Hands` or (2, 3) array, m, world frame (checked by `check_hands`)
    jaws : the gripper (`Jaws`: max_opening, finger_depth, pad size, m)
    settings : `ContactSettings` — clearance (m, smallest distance from a contact point to either
        hand) and spacing (m, mean distance between sampled entry points); antipodal_angle : rad
    seed : seed of the sampling generator (the candidate set is cached per object and settings)
    Raises `NoCandidates` saying whether no feature fits the opening or the hands' clearance took them all.
    """
    hands = hands if isinstance(hands, Hands) else check_hands(obj, hands)
    max_opening, finger_depth = jaws.max_opening, jaws.finger_depth
    clearance, spacing = settings.clearance, settings.spacing
    if not 0.0 <= antipodal_angle < np.pi / 2:
        raise GraspSettingsError(f"antipodal_angle: {antipodal_angle} rad; expected in [0, pi/2)")
    objMo = np.linalg.inv(obj.pose)
    mesh = obj.mesh.copy()
    mesh.apply_transform(objMo)
    count = _sample_count(mesh, spacing)
    if count > MAX_SAMPLES:
        raise GraspSettingsError(f"[contact].spacing {spacing:g} m on {obj.name!r} ({mesh.area:.4g} m² of "
                                 f"surface) would sample {count:,} points, more than {MAX_SAMPLES:,}: raise "
                                 "spacing, or check the mesh's units (scale)", key="[contact].spacing")
    n_antipodal, objcand = _object_candidates(_MeshKey(mesh), jaws, float(spacing), float(antipodal_angle),
                                              seed, settings.pad_coverage, settings.pad_tolerance)
    if n_antipodal == 0:
        raise NoCandidates(f"object {obj.name!r} has no antipodal feature the gripper can take: none is "
                           f"thinner than max_opening {max_opening} m within finger_depth {finger_depth} m "
                           "of an edge; use a gripper with a wider opening or longer fingers")
    if len(objcand) == 0:
        raise NoCandidates(f"object {obj.name!r}: no antipodal feature has room for both "
                           f"{jaws.pad_length} x {jaws.pad_width} m pads ([contact].pad_coverage "
                           f"{settings.pad_coverage} of each pad over material, within "
                           f"[contact].pad_tolerance {settings.pad_tolerance} m); lower pad_coverage or "
                           "use a gripper with smaller pads")
    cand = _placed(objcand, obj.pose)
    near = np.linalg.norm(cand.points[:, None, :] - hands.points[None], axis=2).min(axis=1)
    keep = near >= clearance
    if not keep.any():
        raise NoCandidates(f"all {len(cand)} candidates on {obj.name!r} lie within clearance {clearance} m "
                           f"of a hand (farthest at {near.max():.3f} m); reduce clearance")
    return cand.take(keep)


def to_object_frame(obj, points) -> np.ndarray:
    """World points (n, 3), m, expressed in `obj`'s object frame (objMo · p)."""
    objMo = np.linalg.inv(obj.pose)
    return np.asarray(points, dtype=float) @ objMo[:3, :3].T + objMo[:3, 3]


class _MeshKey:
    """Hashes a mesh by its vertices and faces so the candidate cache can key on it."""

    def __init__(self, mesh: trimesh.Trimesh):
        self.mesh = mesh
        self.digest = hashlib.blake2b(np.ascontiguousarray(mesh.vertices).tobytes()
                                      + np.ascontiguousarray(mesh.faces).tobytes()).digest()

    def __hash__(self):
        return hash(self.digest)

    def __eq__(self, other):
        return isinstance(other, _MeshKey) and self.digest == other.digest


@functools.lru_cache(maxsize=32)
def _object_candidates(key: _MeshKey, jaws: Jaws, spacing, antipodal_angle, seed, coverage,
                       tolerance) -> tuple[int, Candidates]:
    """Steps 1–4 in the object frame, cached per mesh, gripper and settings → (number of candidates
    before the pads' rule, candidates after it)."""
    cand = _antipodal(key.mesh, jaws, spacing, antipodal_angle, seed)
    covered = pad_coverage(key.mesh, cand, jaws, tolerance) >= coverage
    return len(cand), cand.take(covered.all(axis=1))


def _antipodal(mesh, jaws: Jaws, spacing, antipodal_angle, seed) -> Candidates:
    """Steps 1–3 in the object frame."""
    max_opening, finger_depth = jaws.max_opening, jaws.finger_depth
    rng = np.random.default_rng(seed)
    weight = _side_weight(mesh)
    entry, face = trimesh.sample.sample_surface(mesh, _sample_count(mesh, spacing), face_weight=weight, seed=rng)
    normal = mesh.face_normals[face]
    exit_, exit_normal, hit = _first_hit(mesh, entry - RAY_OFFSET * normal, -normal)
    width = np.linalg.norm(exit_ - entry, axis=1)
    ok = hit & (width >= MIN_WIDTH) & (width <= max_opening)
    ok &= np.einsum("ij,ij->i", exit_normal, normal) <= -np.cos(antipodal_angle)
    entry, normal, exit_, width = entry[ok], normal[ok], exit_[ok], width[ok]
    axis = (exit_ - entry) / width[:, None]
    mid = 0.5 * (entry + exit_)
    approach, reach = _approach(mesh, mid, axis)
    ok = (reach <= finger_depth) & _jaws_free(mesh, entry + RAY_OFFSET * normal, exit_ + RAY_OFFSET * axis,
                                              -approach, reach)
    return Candidates(*(_frozen(a[ok]) for a in (mid, normal, axis, width, approach)))


def _side_weight(mesh) -> np.ndarray:
    """(F,) m², the area of each face sampled in step 1 (0 for faces facing away from `SIDE`)."""
    return mesh.area_faces * (mesh.face_normals @ SIDE > 0.0)


def _sample_count(mesh, spacing: float) -> int:
    """How many entry points step 1 draws: one per spacing² of sampled area."""
    return max(1, int(np.ceil(_side_weight(mesh).sum() / spacing**2)))


def _approach(mesh, mid: np.ndarray, axis: np.ndarray):
    """For each midpoint: the approach direction (n, 3) and the distance (n,) to the nearest way out."""
    u, v = perpendicular_basis(axis)
    angle = 2 * np.pi * np.arange(N_APPROACH) / N_APPROACH
    out = np.cos(angle)[None, :, None] * u[:, None] + np.sin(angle)[None, :, None] * v[:, None]  # (n, k, 3)
    origins = np.repeat(mid, N_APPROACH, axis=0)
    location, _, hit = _first_hit(mesh, origins, out.reshape(-1, 3))
    distance = np.where(hit, np.linalg.norm(location - origins, axis=1), np.inf).reshape(-1, N_APPROACH)
    best = distance.argmin(axis=1)
    rows = np.arange(len(mid))
    return -out[rows, best], distance[rows, best]


def pad_coverage(mesh, cand: Candidates, jaws: Jaws, tolerance: float) -> np.ndarray:
    """(n, 2) fraction of each pad's cells over material (step 4): entry jaw, exit jaw.

    mesh : the object's `trimesh.Trimesh` in the frame of `cand` (m); jaws : the pad size (m);
    tolerance : m, largest distance from the contact plane to the surface under a counted corner.
    """
    n, k = len(cand), PAD_CELLS + 1
    if n == 0:
        return np.zeros((0, 2))
    s = np.linspace(-0.5, 0.5, k)[:, None, None]
    along = (s * jaws.pad_length * cand.approaches[None]).reshape(k, 1, n, 3)
    across = (s * jaws.pad_width * cross(cand.approaches, cand.axes)[None]).reshape(1, k, n, 3)
    grid = (along + across).reshape(k * k, n, 3)                                  # (k², n, 3)
    half = 0.5 * cand.widths[:, None] * cand.axes
    entry = cand.points - half - PAD_STANDOFF * cand.axes
    exit_ = cand.points + half + PAD_STANDOFF * cand.axes
    origins = np.stack([entry + grid, exit_ + grid])                              # (2, k², n, 3)
    directions = np.broadcast_to(np.stack([cand.axes, -cand.axes])[:, None], origins.shape)
    origins, directions = origins.reshape(-1, 3), directions.reshape(-1, 3)
    triangle = mesh.ray.intersects_first(origins, directions)
    normal = mesh.face_normals[triangle]                     # row −1 for a miss, masked below
    facing = np.einsum("ij,ij->i", normal, directions)      # < 0: the ray meets the face's outside
    depth = np.einsum("ij,ij->i", mesh.triangles[triangle, 0] - origins, normal) / np.where(
        facing < 0.0, facing, -1.0)
    over = (triangle >= 0) & (facing < 0.0) & (np.abs(depth - PAD_STANDOFF) <= tolerance)
    corner = over.reshape(2, k, k, n)
    cell = corner[:, :-1, :-1] & corner[:, 1:, :-1] & corner[:, :-1, 1:] & corner[:, 1:, 1:]
    return cell.mean(axis=(1, 2)).T


def _jaws_free(mesh, pad_entry: np.ndarray, pad_exit: np.ndarray, out: np.ndarray, reach: np.ndarray):
    """Whether both jaws can slide in along −`out` over `reach` (+ `JAW_MARGIN`) without meeting the object.

    pad_entry, pad_exit : (n, 3) points just outside the surface where the jaws touch; out : (n, 3).
    """
    origins = np.vstack([pad_entry, pad_exit])
    location, _, hit = _first_hit(mesh, origins, np.vstack([out, out]))
    distance = np.where(hit, np.linalg.norm(location - origins, axis=1), np.inf).reshape(2, -1)
    return (distance > reach + JAW_MARGIN).all(axis=0)


def _first_hit(mesh, origins: np.ndarray, directions: np.ndarray):
    """First intersection of each ray: location (n, 3), hit face normal (n, 3), hit mask (n,)."""
    location = np.zeros_like(origins)
    normal = np.zeros_like(origins)
    hit = np.zeros(len(origins), dtype=bool)
    if len(origins) == 0:
        return location, normal, hit
    loc, ray, tri = mesh.ray.intersects_location(origins, directions, multiple_hits=False)
    location[ray], normal[ray], hit[ray] = loc, mesh.face_normals[tri], True
    return location, normal, hit


def _placed(cand: Candidates, oMobj: np.ndarray) -> Candidates:
    R, p = oMobj[:3, :3], oMobj[:3, 3]
    return Candidates(points=_frozen(cand.points @ R.T + p), normals=_frozen(cand.normals @ R.T),
                      axes=_frozen(cand.axes @ R.T), widths=cand.widths,
                      approaches=_frozen(cand.approaches @ R.T))


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a
