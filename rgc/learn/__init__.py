"""Training the learned Board Detector (``rgc train-detector``, extra ``rgc[learn]``).

``dataset`` renders the training views (sim.keypoint_views) into arrays, ``network`` is the
keypoint network (PyTorch), ``train`` fits it and exports it to ONNX. Only this package
imports PyTorch, and only when training: inference (perception.learned_keypoints) runs the
exported network with OpenCV's DNN module, which the default install has.
"""
