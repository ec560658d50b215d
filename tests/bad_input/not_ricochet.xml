<?xml version="1.0"?>
<Simulation version="1"/>
