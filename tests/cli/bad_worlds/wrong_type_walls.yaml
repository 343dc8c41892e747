arena: {width: 10, height: 10, walls: 1}
