objects: {id: box1}
