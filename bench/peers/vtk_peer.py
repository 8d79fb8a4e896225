"""vtk_peer.py -- VTK's side of the peer comparison (make bench-peers).

Renders one case written by `sf_peer prep` (NAME.raw, NAME.txt, NAME.cam) with
vtkFixedPointVolumeRayCastMapper and the workload of bench/peers/sf_peer.c:
512x512, grey ramp colour, opacity 0:0 40:0 80:0.1 255:0.5 per voxel (the scalar
opacity unit distance is the smallest spacing), sample distance one voxel,
trilinear, parallel projection, Blinn-Phong ka 0.3 kd 0.7 ks 0.2 n 20 under the
renderer's headlight when shaded. VTK's fixed-point caster stops a ray at a
remaining transparency below 255/32767 (0.0078), the workload's 0.008.

usage: vtk_peer.py CASE SHADE THREADS FRAMES SAVE_DIR SAVE_FRAMES
Prints "ms_per_frame X" (wall time of the render window's Render(), the median
of frames 1..FRAMES after the untimed frame 0, as sf_peer and volpack_peer do),
"cpu_ms_per_frame X" (the process's CPU time over all threads, median) and
"mapper_ms_per_frame X" (the mapper's own time to draw, median); writes SAVE_DIR/frameNNN.ppm for the listed frames.
Run by the system python3 under xvfb-run.
"""
import statistics
import sys
import time

from vtkmodules.vtkCommonCore import vtkMultiThreader
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkImageReader, vtkPNMWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the render window's implementation)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

IMG = 512


def main():
    case, shade, threads, frames, save, save_frames = sys.argv[1:7]
    shade, threads, frames = int(shade), int(threads), int(frames)
    save_frames = {int(x) for x in save_frames.split(",") if x}
    meta = dict(line.split(None, 1) for line in open(case + ".txt"))
    dims = [int(x) for x in meta["dims"].split()]
    sp = [float(x) for x in meta["spacing"].split()]
    cams = [[float(x) for x in line.split()] for line in open(case + ".cam")]
    frames = min(frames, len(cams) - 1)

    vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
    reader = vtkImageReader()
    reader.SetFileName(case + ".raw")
    reader.SetDataScalarTypeToUnsignedChar()
    reader.SetNumberOfScalarComponents(1)
    reader.SetFileDimensionality(3)
    reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
    reader.SetDataSpacing(*sp)
    reader.SetDataOrigin(0.0, 0.0, 0.0)
    reader.SetHeaderSize(0)
    reader.FileLowerLeftOn()  # voxel (x, y, z) is byte x + X (y + Y z), as written
    reader.Update()

    color = vtkColorTransferFunction()
    color.AddRGBPoint(0.0, 0.0, 0.0, 0.0)
    color.AddRGBPoint(255.0, 1.0, 1.0, 1.0)
    opacity = vtkPiecewiseFunction()
    for v, a in ((0.0, 0.0), (40.0, 0.0), (80.0, 0.1), (255.0, 0.5)):
        opacity.AddPoint(v, a)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(min(sp))
    prop.SetInterpolationTypeToLinear()
    if shade:
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.2)
        prop.SetSpecularPower(20.0)
    else:
        prop.ShadeOff()

    mapper = vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetNumberOfThreads(threads)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOff()
    mapper.SetSampleDistance(min(sp))
    mapper.SetInteractiveSampleDistance(min(sp))
    mapper.SetImageSampleDistance(1.0)
    mapper.SetMinimumImageSampleDistance(1.0)
    mapper.SetMaximumImageSampleDistance(1.0)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    ren = vtkRenderer()
    ren.SetBackground(0.0, 0.0, 0.0)
    ren.AddVolume(volume)
    win = vtkRenderWindow()
    win.SetSize(IMG, IMG)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()

    walls, cpus, mappers = [], [], []
    for i in range(frames + 1):
        c = cams[i]
        cam.SetPosition(c[0], c[1], c[2])
        cam.SetFocalPoint(c[3], c[4], c[5])
        cam.SetViewUp(c[6], c[7], c[8])
        cam.SetParallelScale(0.5 * c[9])
        ren.ResetCameraClippingRange()
        t0, c0 = time.perf_counter(), time.process_time()
        win.Render()
        t, ct = time.perf_counter() - t0, time.process_time() - c0
        if i > 0:
            walls.append(t)
            cpus.append(ct)
            mappers.append(mapper.GetTimeToDraw())
        if i in save_frames:
            grab = vtkWindowToImageFilter()
            grab.SetInput(win)
            grab.ReadFrontBufferOff()
            grab.Update()
            w = vtkPNMWriter()
            w.SetInputConnection(grab.GetOutputPort())
            w.SetFileName("%s/frame%03d.ppm" % (save, i))
            w.Write()
    print("ms_per_frame %.3f" % (1e3 * statistics.median(walls)))
    print("cpu_ms_per_frame %.3f" % (1e3 * statistics.median(cpus)))
    print("mapper_ms_per_frame %.3f" % (1e3 * statistics.median(mappers)))


if __name__ == "__main__":
    main()
