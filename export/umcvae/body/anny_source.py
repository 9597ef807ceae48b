"""The only module that imports `anny` (a build-time dependency: export/requirements-body.txt).

Reads anny's default full-body model (MakeHuman / MPFB2 base mesh, CC0 data) in its own rest
pose (A-pose, Z up, facing -Y, metres) for given phenotype values.
"""
import numpy as np

ANNY_VERSION = "0.6.2"


def load_anny_model():
    import torch
    import anny
    if anny.__version__ != ANNY_VERSION:  # the bone table in rig.py was made for this version
        raise RuntimeError(f"anny {anny.__version__} installed, the build expects {ANNY_VERSION}")
    torch.set_num_threads(1)  # same arithmetic every run, and the machine is shared
    return anny.Anny()


def anny_rest(model, **phenotype):
    """Rest A-pose of `model` for phenotype values (default 0.5 each).

    Returns dict: vertices [V,3] float64, bone_heads [B,3], weights [V,B] dense (rows sum to 1),
    faces [F,3] int64, uv_faces [F,3] int64 (indices into uvs), uvs [U,2], bone_labels, bone_parents.
    """
    import torch
    labels = model.phenotype_labels
    unknown = set(phenotype) - set(labels)
    if unknown:
        raise ValueError(f"unknown anny phenotypes {sorted(unknown)}; known: {labels}")
    values = torch.tensor([[phenotype.get(k, 0.5) for k in labels]], dtype=model.dtype)
    coeffs = model._get_phenotype_blendshape_coefficients(
        values, torch.zeros(1, len(model.local_change_labels), dtype=model.dtype),
        torch.zeros(1, len(model.facial_action_labels), dtype=model.dtype))
    with torch.no_grad():
        rest = model.get_rest_model(coeffs)
    vertices = rest["rest_vertices"][0].numpy().astype(np.float64)
    idx = model.vertex_bone_indices.numpy()
    w = model.vertex_bone_weights.numpy().astype(np.float64)
    dense = np.zeros((len(vertices), len(model.bone_labels)))
    np.add.at(dense, (np.repeat(np.arange(len(vertices)), idx.shape[1]), idx.reshape(-1)), w.reshape(-1))
    return {
        "vertices": vertices,
        "bone_heads": rest["rest_bone_heads"][0].numpy().astype(np.float64),
        "weights": dense,
        "faces": model.faces.numpy().astype(np.int64),
        "uv_faces": model.face_texture_coordinate_indices.numpy().astype(np.int64),
        "uvs": model.texture_coordinates.numpy().astype(np.float64),
        "bone_labels": list(model.bone_labels),
        "bone_parents": list(model.bone_parents),
    }
