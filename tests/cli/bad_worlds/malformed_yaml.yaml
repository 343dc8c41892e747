arena: {width: 10, height: 10
objects: []
