"""UM-CVAE (Zhong et al., ECCV 2022): data, body, model, training, evaluation and ONNX export."""
