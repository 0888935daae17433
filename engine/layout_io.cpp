// placeholder until the layout module lands
