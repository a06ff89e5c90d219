a: !radians "(lambda: len(().__class__.__base__.__subclasses__()))()"
