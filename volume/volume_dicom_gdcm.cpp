// volume_dicom_gdcm.cpp — the thin C++ shim over GDCM (volume_dicom_gdcm.h): read a
// DICOM file's tags and decoded pixels, write one slice, make a UID. No decisions are
// taken here; volume_dicom.c does the rest in C.
#include "volume_dicom_gdcm.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gdcmAttribute.h>
#include <gdcmDataElement.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmUIDGenerator.h>

struct sf_dcm {
    gdcm::SmartPointer<gdcm::File> file;
    std::vector<char> px;
    int dims[3] = {0, 0, 0};
    int bits = 0, is_signed = 0, samples = 0;
    bool have_px = false;
};

/* GDCM prints warnings and errors on stderr; a reader's failure is one line, ours. */
static void quiet()
{
    gdcm::Trace::SetDebug(false);
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
}

static void say(char *msg, size_t cap, const char *what)
{
    if (msg && cap)
        std::snprintf(msg, cap, "%s", what);
}

extern "C" sf_dcm *sf_dcm_open(const void *buf, size_t len, int want_pixels, char *msg, size_t cap)
{
    try {
        quiet();
        sf_dcm *d = new sf_dcm;
        std::istringstream is(std::string(static_cast<const char *>(buf), len));
        if (want_pixels) {
            gdcm::ImageReader r;
            r.SetStream(is);
            if (!r.Read()) {
                delete d;
                say(msg, cap, "GDCM cannot read it as a DICOM image");
                return nullptr;
            }
            d->file = &r.GetFile();
            const gdcm::Image &im = r.GetImage();
            const unsigned int *dm = im.GetDimensions();
            d->dims[0] = (int)dm[0];
            d->dims[1] = (int)dm[1];
            d->dims[2] = im.GetNumberOfDimensions() > 2 ? (int)dm[2] : 1;
            const gdcm::PixelFormat &pf = im.GetPixelFormat();
            d->bits = pf.GetBitsAllocated();
            d->is_signed = pf.GetPixelRepresentation() != 0;
            d->samples = pf.GetSamplesPerPixel();
            unsigned long n = im.GetBufferLength();
            d->px.resize(n ? n : 1);
            if (!im.GetBuffer(d->px.data())) {
                delete d;
                say(msg, cap, "GDCM cannot decode the pixel data");
                return nullptr;
            }
            d->px.resize(n);
            d->have_px = true;
        } else {
            gdcm::Reader r;
            r.SetStream(is);
            std::set<gdcm::Tag> skip;
            if (!r.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010), skip)) {
                delete d;
                say(msg, cap, "GDCM cannot read it as a DICOM file");
                return nullptr;
            }
            d->file = &r.GetFile();
        }
        return d;
    } catch (const std::exception &e) {
        say(msg, cap, e.what());
    } catch (...) {
        say(msg, cap, "GDCM failed reading it");
    }
    return nullptr;
}

extern "C" long sf_dcm_string(const sf_dcm *d, unsigned group, unsigned element, char *buf, size_t cap)
{
    if (cap)
        buf[0] = '\0';
    try {
        gdcm::Tag t((uint16_t)group, (uint16_t)element);
        const gdcm::DataSet &ds = group == 0x0002 ? d->file->GetHeader() : d->file->GetDataSet();
        if (!ds.FindDataElement(t))
            return -1;
        gdcm::StringFilter sf;
        sf.SetFile(*d->file);
        std::string s = sf.ToString(t);
        if (cap)
            std::snprintf(buf, cap, "%s", s.c_str());
        return (long)s.size();
    } catch (...) {
        return -1;
    }
}

extern "C" int sf_dcm_pixels(const sf_dcm *d, int dims[3], int *bits, int *is_signed, int *samples,
                             const void **px, size_t *bytes)
{
    if (!d->have_px)
        return -1;
    std::memcpy(dims, d->dims, sizeof d->dims);
    *bits = d->bits;
    *is_signed = d->is_signed;
    *samples = d->samples;
    *px = d->px.data();
    *bytes = d->px.size();
    return 0;
}

extern "C" void sf_dcm_close(sf_dcm *d) { delete d; }

extern "C" int sf_dcm_new_uid(char *buf, size_t cap)
{
    try {
        gdcm::UIDGenerator g;
        const char *u = g.Generate();
        if (!u || std::strlen(u) + 1 > cap)
            return -1;
        std::snprintf(buf, cap, "%s", u);
        return 0;
    } catch (...) {
        return -1;
    }
}

extern "C" int sf_dcm_write_slice(const char *path, const sf_dcm_slice_out *s, char *msg, size_t cap)
{
    try {
        quiet();
        gdcm::ImageWriter w;
        gdcm::Image &im = w.GetImage();
        im.SetNumberOfDimensions(2);
        im.SetDimension(0, (unsigned)s->cols);
        im.SetDimension(1, (unsigned)s->rows);
        gdcm::PixelFormat pf(s->bits == 8 ? (s->is_signed ? gdcm::PixelFormat::INT8 : gdcm::PixelFormat::UINT8)
                                          : (s->is_signed ? gdcm::PixelFormat::INT16 : gdcm::PixelFormat::UINT16));
        im.SetPixelFormat(pf);
        im.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
        im.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
        double sp[3] = {s->pixel_spacing[1], s->pixel_spacing[0], s->thickness};
        im.SetSpacing(sp);
        for (unsigned i = 0; i < 3; i++)
            im.SetOrigin(i, s->ipp[i]); /* all three: SetOrigin(double[]) keeps only two of a 2-D image */
        im.SetDirectionCosines(s->iop);
        im.SetSlope(s->slope);
        im.SetIntercept(s->inter);
        size_t n = (size_t)s->cols * (size_t)s->rows * (size_t)(s->bits / 8);
        gdcm::DataElement pd(gdcm::Tag(0x7fe0, 0x0010));
        pd.SetByteValue(static_cast<const char *>(s->px), (uint32_t)n);
        im.SetDataElement(pd);

        gdcm::DataSet &ds = w.GetFile().GetDataSet();
        gdcm::Attribute<0x0008, 0x0016> sop_class = {"1.2.840.10008.5.1.4.1.1.2"}; // CT Image Storage
        ds.Replace(sop_class.GetAsDataElement());
        gdcm::Attribute<0x0008, 0x0060> modality = {"CT"};
        ds.Replace(modality.GetAsDataElement());
        gdcm::UIDGenerator g;
        gdcm::Attribute<0x0008, 0x0018> sop_inst = {g.Generate()};
        ds.Replace(sop_inst.GetAsDataElement());
        gdcm::Attribute<0x0020, 0x000d> study = {s->study_uid};
        ds.Replace(study.GetAsDataElement());
        gdcm::Attribute<0x0020, 0x000e> series = {s->series_uid};
        ds.Replace(series.GetAsDataElement());
        gdcm::Attribute<0x0020, 0x0052> frame = {s->frame_uid};
        ds.Replace(frame.GetAsDataElement());
        gdcm::Attribute<0x0020, 0x0013> inst = {s->instance};
        ds.Replace(inst.GetAsDataElement());
        gdcm::Attribute<0x0018, 0x0050> thick = {s->thickness};
        ds.Replace(thick.GetAsDataElement());
        w.SetFileName(path);
        if (!w.Write()) {
            say(msg, cap, "GDCM cannot write the slice");
            return -1;
        }
        return 0;
    } catch (const std::exception &e) {
        say(msg, cap, e.what());
    } catch (...) {
        say(msg, cap, "GDCM failed writing the slice");
    }
    return -1;
}
