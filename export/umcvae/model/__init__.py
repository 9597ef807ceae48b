"""UM-CVAE (Zhong et al., ECCV 2022, section 3.1 and Fig. 2), one module per box of Fig. 2:

    config            ModelConfig: every size and switch of the network, checked
    agnostic_encoder  ActionAgnosticEncoder (AAGE): motion -> mu, logvar; 6 temporal convs, instance norm
    aware_encoder     ActionAwareEncoder (AAWE): motion + label -> f_st; label joint, GAGCN, temporal convs
                      GAGCNLayer: one gating-adjacency graph conv (Zhong et al., CVPR 2022)
                      FiLMGenerator (Phi): f_st -> gamma, beta; one Linear to 2 * latent_dim
                      ActionBias: the "w/o FiLM" ablation, ACTOR's per-action bias (gamma = 1)
    temporal_decoder  TemporalDecoder: z, gamma, beta, T -> motion; time encoding, stacked GRUs,
                      latent reinforcement (z added to the inputs of GRUs 2..), the dynamics switches
    cvae              UMCVAE, the whole CVAE used for training; model_config_of and
                      model_from_checkpoint read checkpoints (with the defaults of older files)

Shapes: B batch, T frames, 147 pose channels (see umcvae.skeleton: 24 x 6D + root translation).
"""
from umcvae.model.agnostic_encoder import ActionAgnosticEncoder
from umcvae.model.aware_encoder import ActionAwareEncoder, ActionBias, FiLMGenerator, GAGCNLayer
from umcvae.model.config import AAGE_READOUTS, DECODER_INPUTS, MODULATIONS, ModelConfig
from umcvae.model.cvae import UMCVAE, count_parameters, model_config_of, model_from_checkpoint
from umcvae.model.temporal_decoder import TemporalDecoder, constant_schedule, film, length_tensor

__all__ = ["AAGE_READOUTS", "DECODER_INPUTS", "MODULATIONS", "ActionAgnosticEncoder", "ActionAwareEncoder",
           "ActionBias", "FiLMGenerator", "GAGCNLayer", "ModelConfig", "TemporalDecoder", "UMCVAE",
           "constant_schedule", "count_parameters", "film", "length_tensor", "model_config_of",
           "model_from_checkpoint"]
