"""The steps between the decoder's output and the skinned body, in one unit (umcvae.motion.run)."""
from umcvae.motion.run import MOTION_STEPS, MotionRequest, run, step_settings

__all__ = ["MOTION_STEPS", "MotionRequest", "run", "step_settings"]
