"""python -m umcvae.model: the parameter count of each part of the default model."""
import json

from umcvae.model import UMCVAE, ModelConfig, count_parameters

m = UMCVAE(ModelConfig())
print(json.dumps({name: count_parameters(child) for name, child in m.named_children()}, indent=1))
