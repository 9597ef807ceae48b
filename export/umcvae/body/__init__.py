"""The body: an open CC0 mesh rigged to SMPL's 24 joints, and SMPL-style skinning in torch.

asset.py (BodyAsset, load_body, leg_length_m) reads public/models/body.glb; lbs.py holds the pure
skinning functions; model.py the BodyModel module; build.py / from_smpl.py make assets.
"""
from umcvae.body.asset import BodyAsset, leg_length_m, load_body, pelvis_height_m
from umcvae.body.model import BodyModel, vertex_subset

__all__ = ["BodyAsset", "BodyModel", "leg_length_m", "load_body", "pelvis_height_m", "vertex_subset"]
