arena: {width: 10, heigth: 10}
