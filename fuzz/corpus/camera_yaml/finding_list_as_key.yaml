[1, 2]: 3
image_size: [640, 480]
