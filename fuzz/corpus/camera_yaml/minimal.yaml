image_size: [640, 480]
camera_matrix: [[500, 0, 320], [0, 510, 240], [0, 0, 1]]
