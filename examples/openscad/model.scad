// A dome: the upper cap of a sphere (radius 100 mm) cut at z = 60. pipeline.py keeps the
// faces whose normal points up (the curved cap, a disk) and flattens them as fabric.
$fn = 48;
intersection() {
    sphere(r = 100);
    translate([0, 0, 60 + 50]) cube([220, 220, 100], center = true);
}
